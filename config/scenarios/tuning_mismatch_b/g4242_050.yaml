# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 50
name: g4242_050
seed: 426495379
speed_mps: 37.51
track:
  geo_origin:
    lat_deg: 52.12207
    lon_deg: -0.54389
    heading_deg: 13.9
  sections:
  - kind: straight
    length_m: 728.2
  - kind: transition
    length_m: 70.1
  - kind: curve
    length_m: 204.4
    radius_m: 2343.1
    cant_mm: 60.0
    direction: right
  - kind: transition
    length_m: 70.1
  - kind: straight
    length_m: 166.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 761.1
    end_m: 787.7
    condition: low
  - start_m: 1098.7
    end_m: 1147.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.09
truth:
  vehicle: vehicles/g4242_050.yaml
  creep_coefficient_scale: 0.82
track_database:
  radius_scale: 1.071
  cant_offset_mm: -11.9
  chainage_offset_m: 13.4
positioning:
  odometry_scale_error: -0.0139
  gnss_noise_m: 4.64
