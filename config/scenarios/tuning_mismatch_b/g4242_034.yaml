# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 34
name: g4242_034
seed: 1967399454
speed_mps: 47.59
track:
  geo_origin:
    lat_deg: 52.53439
    lon_deg: 0.06312
    heading_deg: 294.6
  sections:
  - kind: straight
    length_m: 667.1
  - kind: transition
    length_m: 131.0
  - kind: curve
    length_m: 399.4
    radius_m: 3150.1
    cant_mm: 70.0
    direction: left
  - kind: transition
    length_m: 131.0
  - kind: straight
    length_m: 244.1
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.68
truth:
  vehicle: vehicles/g4242_034.yaml
  creep_coefficient_scale: 0.88
track_database:
  radius_scale: 1.071
  cant_offset_mm: -6.9
  chainage_offset_m: -2.9
positioning:
  odometry_scale_error: 0.0144
  gnss_noise_m: 4.26
