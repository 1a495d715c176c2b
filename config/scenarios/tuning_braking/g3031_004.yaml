# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 4
name: g3031_004
seed: 2141190189
speed_profile:
- chainage_m: 0
  speed_mps: 32.93
- chainage_m: 1014.9
  speed_mps: 32.93
- chainage_m: 1545.0
  speed_mps: 0
  dwell_s: 28.9
- chainage_m: 1970.1
  speed_mps: 22.69
track:
  geo_origin:
    lat_deg: 53.09006
    lon_deg: -0.59023
    heading_deg: 311.0
  sections:
  - kind: straight
    length_m: 772.0
  - kind: transition
    length_m: 61.6
  - kind: curve
    length_m: 348.8
    radius_m: 3360.8
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 61.6
  - kind: straight
    length_m: 42.5
  - kind: transition
    length_m: 96.1
  - kind: curve
    length_m: 233.0
    radius_m: 832.2
    cant_mm: 110.0
    direction: right
  - kind: transition
    length_m: 96.1
  - kind: straight
    length_m: 268.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.04
truth:
  vehicle: vehicles/g3031_004.yaml
  creep_coefficient_scale: 0.968
track_database:
  radius_scale: 0.944
  cant_offset_mm: -0.2
  chainage_offset_m: 4.1
positioning:
  odometry_scale_error: -0.0105
  gnss_noise_m: 3.46
