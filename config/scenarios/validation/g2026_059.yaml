# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 59
name: g2026_059
seed: 1380272472
speed_mps: 30.01
track:
  geo_origin:
    lat_deg: 51.59387
    lon_deg: -2.76571
    heading_deg: 30.6
  sections:
  - kind: straight
    length_m: 785.8
  - kind: transition
    length_m: 53.9
  - kind: curve
    length_m: 358.5
    radius_m: 1117.1
    cant_mm: 80.0
    direction: right
  - kind: transition
    length_m: 53.9
  - kind: straight
    length_m: 179.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 770.1
    end_m: 823.9
    condition: low
  - start_m: 886.7
    end_m: 1070.4
    condition: very_low
  - start_m: 1127.7
    end_m: 1324.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.03
truth:
  vehicle: vehicles/g2026_059.yaml
  creep_coefficient_scale: 1.07
track_database:
  radius_scale: 1.018
  cant_offset_mm: 7.7
  chainage_offset_m: -5.5
positioning:
  odometry_scale_error: 0.0082
  gnss_noise_m: 2.45
