# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 41
name: g4242_041
seed: 1463679716
speed_mps: 23.47
track:
  geo_origin:
    lat_deg: 50.61323
    lon_deg: 0.71942
    heading_deg: 286.2
  sections:
  - kind: straight
    length_m: 668.3
  - kind: transition
    length_m: 46.4
  - kind: curve
    length_m: 283.1
    radius_m: 2869.8
    cant_mm: 25.0
    direction: left
  - kind: transition
    length_m: 46.4
  - kind: straight
    length_m: 46.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 386.3
    radius_m: 4847.8
    cant_mm: 10.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 69.9
  - kind: transition
    length_m: 51.3
  - kind: curve
    length_m: 236.6
    radius_m: 776.8
    cant_mm: 70.0
    direction: left
  - kind: transition
    length_m: 51.3
  - kind: straight
    length_m: 258.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 870.1
    end_m: 985.5
    condition: very_low
  - start_m: 1801.3
    end_m: 1904.5
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.56
truth:
  vehicle: vehicles/g4242_041.yaml
  creep_coefficient_scale: 1.106
track_database:
  radius_scale: 0.992
  cant_offset_mm: -2.4
  chainage_offset_m: 8.0
positioning:
  odometry_scale_error: -0.0074
  gnss_noise_m: 2.39
