# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 10
name: g2027_010
seed: 1275320654
speed_profile:
- chainage_m: 0
  speed_mps: 23.14
- chainage_m: 960.9
  speed_mps: 23.14
- chainage_m: 1120.0
  speed_mps: 12.7
track:
  geo_origin:
    lat_deg: 50.70861
    lon_deg: -2.75608
    heading_deg: 214.6
  sections:
  - kind: straight
    length_m: 664.5
  - kind: transition
    length_m: 45.0
  - kind: curve
    length_m: 250.5
    radius_m: 428.9
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 45.0
  - kind: straight
    length_m: 254.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 994.6
    end_m: 1097.1
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.69
truth:
  vehicle: vehicles/g2027_010.yaml
  creep_coefficient_scale: 0.828
track_database:
  radius_scale: 1.047
  cant_offset_mm: -7.5
  chainage_offset_m: -19.2
positioning:
  odometry_scale_error: -0.0071
  gnss_noise_m: 2.11
