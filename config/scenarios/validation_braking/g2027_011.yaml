# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 11
name: g2027_011
seed: 1817541471
speed_profile:
- chainage_m: 0
  speed_mps: 18.42
- chainage_m: 834.2
  speed_mps: 18.42
- chainage_m: 989.0
  speed_mps: 0
  dwell_s: 25.6
- chainage_m: 1246.7
  speed_mps: 18.42
track:
  geo_origin:
    lat_deg: 52.94059
    lon_deg: -0.5101
    heading_deg: 252.2
  sections:
  - kind: straight
    length_m: 790.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 230.8
    radius_m: 4818.5
    cant_mm: 5.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 77.9
  - kind: transition
    length_m: 40.7
  - kind: curve
    length_m: 181.9
    radius_m: 3335.1
    cant_mm: 15.0
    direction: left
  - kind: transition
    length_m: 40.7
  - kind: straight
    length_m: 181.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.82
truth:
  vehicle: vehicles/g2027_011.yaml
  creep_coefficient_scale: 0.975
track_database:
  radius_scale: 1.022
  cant_offset_mm: -5.4
  chainage_offset_m: -11.4
positioning:
  odometry_scale_error: -0.0143
  gnss_noise_m: 2.56
