# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 32
name: g4242_032
seed: 242289995
speed_mps: 24.29
track:
  geo_origin:
    lat_deg: 51.15409
    lon_deg: 0.38831
    heading_deg: 14.3
  sections:
  - kind: straight
    length_m: 690.3
  - kind: transition
    length_m: 68.9
  - kind: curve
    length_m: 259.1
    radius_m: 4533.9
    cant_mm: 15.0
    direction: right
  - kind: transition
    length_m: 68.9
  - kind: straight
    length_m: 49.0
  - kind: transition
    length_m: 66.0
  - kind: curve
    length_m: 359.7
    radius_m: 4213.2
    cant_mm: 15.0
    direction: left
  - kind: transition
    length_m: 66.0
  - kind: straight
    length_m: 55.6
  - kind: transition
    length_m: 53.5
  - kind: curve
    length_m: 255.9
    radius_m: 2341.4
    cant_mm: 20.0
    direction: left
  - kind: transition
    length_m: 53.5
  - kind: straight
    length_m: 279.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 870.6
    end_m: 957.6
    condition: very_low
  - start_m: 1427.6
    end_m: 1521.6
    condition: very_low
  - start_m: 2041.8
    end_m: 2088.7
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.28
truth:
  vehicle: vehicles/g4242_032.yaml
  creep_coefficient_scale: 0.852
track_database:
  radius_scale: 1.07
  cant_offset_mm: -5.9
  chainage_offset_m: 23.4
positioning:
  odometry_scale_error: -0.0138
  gnss_noise_m: 2.64
