# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 15
name: g2027_015
seed: 1787143172
speed_profile:
- chainage_m: 0
  speed_mps: 35.08
- chainage_m: 1241.1
  speed_mps: 35.08
- chainage_m: 1781.8
  speed_mps: 14.05
track:
  geo_origin:
    lat_deg: 55.87709
    lon_deg: -3.97699
    heading_deg: 71.1
  sections:
  - kind: straight
    length_m: 773.4
  - kind: transition
    length_m: 88.3
  - kind: curve
    length_m: 266.2
    radius_m: 1896.0
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 88.3
  - kind: straight
    length_m: 59.8
  - kind: transition
    length_m: 53.1
  - kind: curve
    length_m: 362.8
    radius_m: 3331.0
    cant_mm: 55.0
    direction: right
  - kind: transition
    length_m: 53.1
  - kind: straight
    length_m: 163.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1279.4
    end_m: 1342.7
    condition: low
  - start_m: 1468.8
    end_m: 1588.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.57
truth:
  vehicle: vehicles/g2027_015.yaml
  creep_coefficient_scale: 0.885
track_database:
  radius_scale: 1.057
  cant_offset_mm: 6.7
  chainage_offset_m: 19.1
positioning:
  odometry_scale_error: 0.0107
  gnss_noise_m: 4.93
