# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 59
name: g4242_059
seed: 800505439
speed_mps: 45.13
track:
  geo_origin:
    lat_deg: 51.11977
    lon_deg: -2.95469
    heading_deg: 212.2
  sections:
  - kind: straight
    length_m: 727.9
  - kind: transition
    length_m: 127.3
  - kind: curve
    length_m: 289.6
    radius_m: 3256.4
    cant_mm: 50.0
    direction: right
  - kind: transition
    length_m: 127.3
  - kind: straight
    length_m: 67.7
  - kind: transition
    length_m: 76.3
  - kind: curve
    length_m: 372.2
    radius_m: 1839.1
    cant_mm: 145.0
    direction: left
  - kind: transition
    length_m: 76.3
  - kind: straight
    length_m: 217.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1063.3
    end_m: 1200.1
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.25
truth:
  vehicle: vehicles/g4242_059.yaml
  creep_coefficient_scale: 1.045
track_database:
  radius_scale: 1.01
  cant_offset_mm: -1.3
  chainage_offset_m: 3.9
positioning:
  odometry_scale_error: 0.0082
  gnss_noise_m: 4.68
