# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 17
name: g719_017
seed: 1759002587
speed_mps: 31.26
track:
  geo_origin:
    lat_deg: 52.35981
    lon_deg: -0.32851
    heading_deg: 280.0
  sections:
  - kind: straight
    length_m: 794.9
  - kind: transition
    length_m: 88.9
  - kind: curve
    length_m: 260.4
    radius_m: 1052.5
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 88.9
  - kind: straight
    length_m: 268.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 722.6
    end_m: 917.4
    condition: very_low
  - start_m: 1131.5
    end_m: 1263.6
    condition: low
  - start_m: 1355.4
    end_m: 1407.8
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.53
truth:
  vehicle: vehicles/g719_017.yaml
  creep_coefficient_scale: 0.839
track_database:
  radius_scale: 0.958
  cant_offset_mm: -9.9
  chainage_offset_m: -24.0
positioning:
  odometry_scale_error: -0.0091
  gnss_noise_m: 4.69
