# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 44
name: g2026_044
seed: 1515268846
speed_mps: 53.49
track:
  geo_origin:
    lat_deg: 54.67513
    lon_deg: -2.03078
    heading_deg: 207.7
  sections:
  - kind: straight
    length_m: 699.9
  - kind: transition
    length_m: 99.5
  - kind: curve
    length_m: 283.0
    radius_m: 3518.2
    cant_mm: 85.0
    direction: right
  - kind: transition
    length_m: 99.5
  - kind: straight
    length_m: 199.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 774.9
    end_m: 856.8
    condition: very_low
  - start_m: 956.2
    end_m: 1077.2
    condition: very_low
  - start_m: 1152.2
    end_m: 1291.2
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.77
truth:
  vehicle: vehicles/g2026_044.yaml
  creep_coefficient_scale: 1.16
track_database:
  radius_scale: 1.029
  cant_offset_mm: 4.9
  chainage_offset_m: -7.3
positioning:
  odometry_scale_error: 0.0077
  gnss_noise_m: 2.34
