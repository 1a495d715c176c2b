# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 47
name: g4242_047
seed: 1145667636
speed_mps: 50.07
track:
  geo_origin:
    lat_deg: 51.01325
    lon_deg: -0.174
    heading_deg: 88.8
  sections:
  - kind: straight
    length_m: 797.3
  - kind: transition
    length_m: 116.7
  - kind: curve
    length_m: 280.2
    radius_m: 4820.6
    cant_mm: 75.0
    direction: left
  - kind: transition
    length_m: 116.7
  - kind: straight
    length_m: 173.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 616.4
    end_m: 695.5
    condition: very_low
  - start_m: 1236.6
    end_m: 1433.1
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.54
truth:
  vehicle: vehicles/g4242_047.yaml
  creep_coefficient_scale: 1.142
track_database:
  radius_scale: 1.022
  cant_offset_mm: 3.4
  chainage_offset_m: -19.2
positioning:
  odometry_scale_error: 0.0127
  gnss_noise_m: 2.86
