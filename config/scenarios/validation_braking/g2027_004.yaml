# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 4
name: g2027_004
seed: 282687135
speed_profile:
- chainage_m: 0
  speed_mps: 20.38
- chainage_m: 689.9
  speed_mps: 20.38
- chainage_m: 853.3
  speed_mps: 8.0
track:
  geo_origin:
    lat_deg: 54.27907
    lon_deg: -2.77809
    heading_deg: 301.7
  sections:
  - kind: straight
    length_m: 788.4
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 288.1
    radius_m: 951.0
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 153.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 768.4
    end_m: 818.6
    condition: low
  - start_m: 894.8
    end_m: 1079.8
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.52
truth:
  vehicle: vehicles/g2027_004.yaml
  creep_coefficient_scale: 1.146
track_database:
  radius_scale: 1.014
  cant_offset_mm: -7.7
  chainage_offset_m: 10.3
positioning:
  odometry_scale_error: 0.0082
  gnss_noise_m: 3.28
