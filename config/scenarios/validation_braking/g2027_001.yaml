# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 1
name: g2027_001
seed: 1475412733
speed_profile:
- chainage_m: 0
  speed_mps: 51.58
- chainage_m: 1105.3
  speed_mps: 51.58
- chainage_m: 1416.3
  speed_mps: 45.24
track:
  geo_origin:
    lat_deg: 53.72061
    lon_deg: -1.43538
    heading_deg: 30.2
  sections:
  - kind: straight
    length_m: 651.3
  - kind: transition
    length_m: 133.7
  - kind: curve
    length_m: 307.5
    radius_m: 2846.2
    cant_mm: 125.0
    direction: right
  - kind: transition
    length_m: 133.7
  - kind: straight
    length_m: 210.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.35
truth:
  vehicle: vehicles/g2027_001.yaml
  creep_coefficient_scale: 0.912
track_database:
  radius_scale: 1.073
  cant_offset_mm: 8.1
  chainage_offset_m: 0.9
positioning:
  odometry_scale_error: 0.008
  gnss_noise_m: 4.55
