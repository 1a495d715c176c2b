# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 46
name: g4242_046
seed: 1069053684
speed_mps: 26.23
track:
  geo_origin:
    lat_deg: 50.44876
    lon_deg: -2.20772
    heading_deg: 184.4
  sections:
  - kind: straight
    length_m: 689.6
  - kind: transition
    length_m: 48.4
  - kind: curve
    length_m: 196.5
    radius_m: 920.1
    cant_mm: 95.0
    direction: right
  - kind: transition
    length_m: 48.4
  - kind: straight
    length_m: 77.0
  - kind: transition
    length_m: 40.7
  - kind: curve
    length_m: 214.3
    radius_m: 4024.6
    cant_mm: 20.0
    direction: right
  - kind: transition
    length_m: 40.7
  - kind: straight
    length_m: 182.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 733.8
    end_m: 923.1
    condition: very_low
  - start_m: 1135.5
    end_m: 1304.8
    condition: very_low
  - start_m: 1411.5
    end_m: 1449.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.26
truth:
  vehicle: vehicles/g4242_046.yaml
  creep_coefficient_scale: 1.126
track_database:
  radius_scale: 0.943
  cant_offset_mm: -2.3
  chainage_offset_m: -7.7
positioning:
  odometry_scale_error: -0.0083
  gnss_noise_m: 2.84
