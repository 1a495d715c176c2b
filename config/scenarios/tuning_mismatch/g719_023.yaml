# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 23
name: g719_023
seed: 195853220
speed_mps: 48.21
track:
  geo_origin:
    lat_deg: 53.20776
    lon_deg: -0.98349
    heading_deg: 330.8
  sections:
  - kind: straight
    length_m: 751.5
  - kind: transition
    length_m: 78.7
  - kind: curve
    length_m: 382.9
    radius_m: 2904.0
    cant_mm: 55.0
    direction: right
  - kind: transition
    length_m: 78.7
  - kind: straight
    length_m: 64.4
  - kind: transition
    length_m: 86.3
  - kind: curve
    length_m: 321.1
    radius_m: 3121.7
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 86.3
  - kind: straight
    length_m: 61.0
  - kind: transition
    length_m: 103.2
  - kind: curve
    length_m: 172.5
    radius_m: 3346.6
    cant_mm: 70.0
    direction: right
  - kind: transition
    length_m: 103.2
  - kind: straight
    length_m: 232.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 818.1
    end_m: 951.1
    condition: low
  - start_m: 2160.6
    end_m: 2302.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.33
truth:
  vehicle: vehicles/g719_023.yaml
  creep_coefficient_scale: 1.177
track_database:
  radius_scale: 0.984
  cant_offset_mm: 6.1
  chainage_offset_m: -1.2
positioning:
  odometry_scale_error: 0.0095
  gnss_noise_m: 2.7
