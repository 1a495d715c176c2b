# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 24
name: g2026_024
seed: 1049285271
speed_mps: 41.83
track:
  geo_origin:
    lat_deg: 55.48956
    lon_deg: 0.88921
    heading_deg: 283.7
  sections:
  - kind: straight
    length_m: 762.1
  - kind: transition
    length_m: 122.2
  - kind: curve
    length_m: 237.6
    radius_m: 4807.8
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 122.2
  - kind: straight
    length_m: 70.3
  - kind: transition
    length_m: 93.0
  - kind: curve
    length_m: 245.2
    radius_m: 3601.7
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 93.0
  - kind: straight
    length_m: 50.0
  - kind: transition
    length_m: 119.7
  - kind: curve
    length_m: 235.1
    radius_m: 2549.0
    cant_mm: 95.0
    direction: left
  - kind: transition
    length_m: 119.7
  - kind: straight
    length_m: 244.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1867.4
    end_m: 2025.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.61
truth:
  vehicle: vehicles/g2026_024.yaml
  creep_coefficient_scale: 0.866
track_database:
  radius_scale: 0.98
  cant_offset_mm: 3.6
  chainage_offset_m: -6.1
positioning:
  odometry_scale_error: 0.012
  gnss_noise_m: 3.66
