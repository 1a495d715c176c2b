# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 2
name: g2026_002
seed: 56090827
speed_mps: 15.66
track:
  geo_origin:
    lat_deg: 54.14313
    lon_deg: 0.61332
    heading_deg: 320.0
  sections:
  - kind: straight
    length_m: 689.3
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 257.0
    radius_m: 461.9
    cant_mm: 60.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 150.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 807.8
    end_m: 962.8
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.28
truth:
  vehicle: vehicles/g2026_002.yaml
  creep_coefficient_scale: 1.081
track_database:
  radius_scale: 1.04
  cant_offset_mm: 10.4
  chainage_offset_m: -19.0
positioning:
  odometry_scale_error: 0.0118
  gnss_noise_m: 3.99
