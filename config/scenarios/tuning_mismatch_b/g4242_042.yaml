# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 42
name: g4242_042
seed: 1770659964
speed_mps: 26.5
track:
  geo_origin:
    lat_deg: 55.76731
    lon_deg: -0.08062
    heading_deg: 13.6
  sections:
  - kind: straight
    length_m: 747.0
  - kind: transition
    length_m: 76.2
  - kind: curve
    length_m: 319.1
    radius_m: 475.8
    cant_mm: 135.0
    direction: right
  - kind: transition
    length_m: 76.2
  - kind: straight
    length_m: 257.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.45
truth:
  vehicle: vehicles/g4242_042.yaml
  creep_coefficient_scale: 1.148
track_database:
  radius_scale: 0.939
  cant_offset_mm: -10.3
  chainage_offset_m: -17.5
positioning:
  odometry_scale_error: -0.0067
  gnss_noise_m: 4.61
