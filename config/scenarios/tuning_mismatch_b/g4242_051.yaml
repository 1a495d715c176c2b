# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 51
name: g4242_051
seed: 507559567
speed_mps: 45.23
track:
  geo_origin:
    lat_deg: 54.71829
    lon_deg: -1.86878
    heading_deg: 108.8
  sections:
  - kind: straight
    length_m: 741.9
  - kind: transition
    length_m: 127.1
  - kind: curve
    length_m: 351.3
    radius_m: 4894.9
    cant_mm: 30.0
    direction: right
  - kind: transition
    length_m: 127.1
  - kind: straight
    length_m: 70.6
  - kind: transition
    length_m: 131.8
  - kind: curve
    length_m: 306.8
    radius_m: 1649.5
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 131.8
  - kind: straight
    length_m: 67.2
  - kind: transition
    length_m: 133.6
  - kind: curve
    length_m: 328.3
    radius_m: 1495.7
    cant_mm: 135.0
    direction: left
  - kind: transition
    length_m: 133.6
  - kind: straight
    length_m: 182.4
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 2091.5
    end_m: 2287.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.6
truth:
  vehicle: vehicles/g4242_051.yaml
  creep_coefficient_scale: 0.963
track_database:
  radius_scale: 1.068
  cant_offset_mm: 0.8
  chainage_offset_m: 9.5
positioning:
  odometry_scale_error: -0.009
  gnss_noise_m: 4.91
