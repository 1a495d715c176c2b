# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 48
name: g4242_048
seed: 2044387955
speed_mps: 24.57
track:
  geo_origin:
    lat_deg: 51.6299
    lon_deg: -1.3245
    heading_deg: 320.6
  sections:
  - kind: straight
    length_m: 754.1
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 349.8
    radius_m: 2685.5
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 177.5
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 969.6
    end_m: 1065.9
    condition: very_low
  - start_m: 1170.9
    end_m: 1213.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.58
truth:
  vehicle: vehicles/g4242_048.yaml
  creep_coefficient_scale: 1.141
track_database:
  radius_scale: 0.946
  cant_offset_mm: -10.9
  chainage_offset_m: 11.2
positioning:
  odometry_scale_error: 0.0075
  gnss_noise_m: 3.34
