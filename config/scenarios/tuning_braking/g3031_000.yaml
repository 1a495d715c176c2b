# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 0
name: g3031_000
seed: 1134258114
speed_profile:
- chainage_m: 0
  speed_mps: 21.37
- chainage_m: 735.6
  speed_mps: 21.37
- chainage_m: 892.3
  speed_mps: 11.11
track:
  geo_origin:
    lat_deg: 51.08348
    lon_deg: -3.15338
    heading_deg: 94.0
  sections:
  - kind: straight
    length_m: 664.6
  - kind: transition
    length_m: 46.6
  - kind: curve
    length_m: 325.4
    radius_m: 3175.4
    cant_mm: 15.0
    direction: left
  - kind: transition
    length_m: 46.6
  - kind: straight
    length_m: 73.0
  - kind: transition
    length_m: 57.9
  - kind: curve
    length_m: 201.4
    radius_m: 1097.5
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 57.9
  - kind: straight
    length_m: 68.8
  - kind: transition
    length_m: 42.3
  - kind: curve
    length_m: 220.6
    radius_m: 568.5
    cant_mm: 85.0
    direction: left
  - kind: transition
    length_m: 42.3
  - kind: straight
    length_m: 223.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 756.1
    end_m: 829.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.98
truth:
  vehicle: vehicles/g3031_000.yaml
  creep_coefficient_scale: 0.906
track_database:
  radius_scale: 0.983
  cant_offset_mm: -4.2
  chainage_offset_m: -7.3
positioning:
  odometry_scale_error: 0.0064
  gnss_noise_m: 2.88
