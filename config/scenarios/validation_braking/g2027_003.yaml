# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 3
name: g2027_003
seed: 1672206213
speed_profile:
- chainage_m: 0
  speed_mps: 22.9
- chainage_m: 978.9
  speed_mps: 22.9
- chainage_m: 1145.7
  speed_mps: 11.68
track:
  geo_origin:
    lat_deg: 50.32698
    lon_deg: -3.58817
    heading_deg: 257.5
  sections:
  - kind: straight
    length_m: 671.2
  - kind: transition
    length_m: 49.9
  - kind: curve
    length_m: 366.0
    radius_m: 3433.8
    cant_mm: 20.0
    direction: right
  - kind: transition
    length_m: 49.9
  - kind: straight
    length_m: 156.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 637.7
    end_m: 829.6
    condition: low
  - start_m: 1052.6
    end_m: 1212.5
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.83
truth:
  vehicle: vehicles/g2027_003.yaml
  creep_coefficient_scale: 0.89
track_database:
  radius_scale: 1.013
  cant_offset_mm: 5.9
  chainage_offset_m: -18.2
positioning:
  odometry_scale_error: 0.0063
  gnss_noise_m: 4.57
