# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 37
name: g2026_037
seed: 217295418
speed_mps: 43.22
track:
  geo_origin:
    lat_deg: 50.97559
    lon_deg: -3.86058
    heading_deg: 314.0
  sections:
  - kind: straight
    length_m: 756.8
  - kind: transition
    length_m: 120.6
  - kind: curve
    length_m: 348.8
    radius_m: 1166.6
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 120.6
  - kind: straight
    length_m: 73.3
  - kind: transition
    length_m: 102.9
  - kind: curve
    length_m: 213.4
    radius_m: 1722.3
    cant_mm: 140.0
    direction: left
  - kind: transition
    length_m: 102.9
  - kind: straight
    length_m: 250.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 760.3
    end_m: 913.3
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.49
truth:
  vehicle: vehicles/g2026_037.yaml
  creep_coefficient_scale: 1.111
track_database:
  radius_scale: 1.041
  cant_offset_mm: 4.4
  chainage_offset_m: -0.2
positioning:
  odometry_scale_error: -0.0149
  gnss_noise_m: 4.01
