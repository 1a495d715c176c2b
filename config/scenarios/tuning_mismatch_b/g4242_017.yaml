# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 17
name: g4242_017
seed: 400862002
speed_mps: 25.8
track:
  geo_origin:
    lat_deg: 55.69341
    lon_deg: -3.20528
    heading_deg: 220.7
  sections:
  - kind: straight
    length_m: 704.8
  - kind: transition
    length_m: 60.6
  - kind: curve
    length_m: 277.5
    radius_m: 4996.7
    cant_mm: 10.0
    direction: right
  - kind: transition
    length_m: 60.6
  - kind: straight
    length_m: 49.5
  - kind: transition
    length_m: 60.4
  - kind: curve
    length_m: 329.6
    radius_m: 337.0
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 60.4
  - kind: straight
    length_m: 75.4
  - kind: transition
    length_m: 42.7
  - kind: curve
    length_m: 216.3
    radius_m: 4759.1
    cant_mm: 15.0
    direction: right
  - kind: transition
    length_m: 42.7
  - kind: straight
    length_m: 211.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1982.7
    end_m: 2051.7
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.64
truth:
  vehicle: vehicles/g4242_017.yaml
  creep_coefficient_scale: 1.029
track_database:
  radius_scale: 1.003
  cant_offset_mm: 0.7
  chainage_offset_m: 21.7
positioning:
  odometry_scale_error: 0.0078
  gnss_noise_m: 4.93
