# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 11
name: g4242_011
seed: 1567483863
speed_mps: 50.56
track:
  geo_origin:
    lat_deg: 51.04994
    lon_deg: -0.51451
    heading_deg: 358.3
  sections:
  - kind: straight
    length_m: 789.2
  - kind: transition
    length_m: 103.0
  - kind: curve
    length_m: 289.8
    radius_m: 4759.7
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 103.0
  - kind: straight
    length_m: 173.2
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1039.2
    end_m: 1102.5
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.16
truth:
  vehicle: vehicles/g4242_011.yaml
  creep_coefficient_scale: 0.922
track_database:
  radius_scale: 0.951
  cant_offset_mm: -9.5
  chainage_offset_m: -15.3
positioning:
  odometry_scale_error: -0.0086
  gnss_noise_m: 2.65
