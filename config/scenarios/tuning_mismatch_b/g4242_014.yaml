# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 14
name: g4242_014
seed: 1208021937
speed_mps: 44.1
track:
  geo_origin:
    lat_deg: 52.85532
    lon_deg: -0.20721
    heading_deg: 345.9
  sections:
  - kind: straight
    length_m: 654.1
  - kind: transition
    length_m: 67.5
  - kind: curve
    length_m: 393.8
    radius_m: 1170.6
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 67.5
  - kind: straight
    length_m: 41.7
  - kind: transition
    length_m: 106.2
  - kind: curve
    length_m: 257.2
    radius_m: 1949.0
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 106.2
  - kind: straight
    length_m: 244.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1092.1
    end_m: 1162.3
    condition: very_low
  - start_m: 1319.2
    end_m: 1388.0
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.39
truth:
  vehicle: vehicles/g4242_014.yaml
  creep_coefficient_scale: 1.008
track_database:
  radius_scale: 0.925
  cant_offset_mm: 9.6
  chainage_offset_m: -6.7
positioning:
  odometry_scale_error: 0.0063
  gnss_noise_m: 4.33
