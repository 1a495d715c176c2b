# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 46
name: g2026_046
seed: 1832335809
speed_mps: 27.63
track:
  geo_origin:
    lat_deg: 54.59241
    lon_deg: -0.09571
    heading_deg: 93.6
  sections:
  - kind: straight
    length_m: 703.9
  - kind: transition
    length_m: 42.9
  - kind: curve
    length_m: 235.1
    radius_m: 2491.1
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 42.9
  - kind: straight
    length_m: 255.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 709.9
    end_m: 881.8
    condition: low
  - start_m: 1012.4
    end_m: 1132.5
    condition: low
  - start_m: 1211.2
    end_m: 1231.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.68
truth:
  vehicle: vehicles/g2026_046.yaml
  creep_coefficient_scale: 1.181
track_database:
  radius_scale: 0.978
  cant_offset_mm: 0.9
  chainage_offset_m: 16.8
positioning:
  odometry_scale_error: -0.0119
  gnss_noise_m: 3.14
