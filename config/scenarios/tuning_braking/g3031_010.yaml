# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 10
name: g3031_010
seed: 318469684
speed_profile:
- chainage_m: 0
  speed_mps: 49.19
- chainage_m: 1756.9
  speed_mps: 49.19
- chainage_m: 2502.6
  speed_mps: 34.98
track:
  geo_origin:
    lat_deg: 50.72694
    lon_deg: -1.58575
    heading_deg: 67.4
  sections:
  - kind: straight
    length_m: 744.5
  - kind: transition
    length_m: 145.6
  - kind: curve
    length_m: 321.4
    radius_m: 1999.8
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 145.6
  - kind: straight
    length_m: 56.1
  - kind: transition
    length_m: 101.7
  - kind: curve
    length_m: 170.3
    radius_m: 4052.0
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 101.7
  - kind: straight
    length_m: 53.7
  - kind: transition
    length_m: 110.7
  - kind: curve
    length_m: 169.8
    radius_m: 1678.7
    cant_mm: 135.0
    direction: left
  - kind: transition
    length_m: 110.7
  - kind: straight
    length_m: 290.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.47
truth:
  vehicle: vehicles/g3031_010.yaml
  creep_coefficient_scale: 1.176
track_database:
  radius_scale: 0.99
  cant_offset_mm: 3.1
  chainage_offset_m: 0.0
positioning:
  odometry_scale_error: -0.0132
  gnss_noise_m: 3.48
