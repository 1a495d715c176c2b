# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 39
name: g4242_039
seed: 1812947542
speed_mps: 16.26
track:
  geo_origin:
    lat_deg: 53.39307
    lon_deg: -1.44829
    heading_deg: 263.6
  sections:
  - kind: straight
    length_m: 705.6
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 316.5
    radius_m: 3439.9
    cant_mm: 10.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 42.6
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 172.6
    radius_m: 347.3
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 76.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 399.8
    radius_m: 4280.1
    cant_mm: 5.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 241.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1617.9
    end_m: 1807.6
    condition: low
  - start_m: 2073.7
    end_m: 2108.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.28
truth:
  vehicle: vehicles/g4242_039.yaml
  creep_coefficient_scale: 1.061
track_database:
  radius_scale: 0.984
  cant_offset_mm: 1.8
  chainage_offset_m: -3.8
positioning:
  odometry_scale_error: -0.0101
  gnss_noise_m: 2.56
