# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 43
name: g2026_043
seed: 1135475685
speed_mps: 53.29
track:
  geo_origin:
    lat_deg: 52.20397
    lon_deg: -0.96031
    heading_deg: 339.5
  sections:
  - kind: straight
    length_m: 738.4
  - kind: transition
    length_m: 135.8
  - kind: curve
    length_m: 193.3
    radius_m: 1669.9
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 135.8
  - kind: straight
    length_m: 189.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 791.1
    end_m: 840.8
    condition: low
  - start_m: 1052.0
    end_m: 1073.1
    condition: low
  - start_m: 1192.0
    end_m: 1241.1
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.91
truth:
  vehicle: vehicles/g2026_043.yaml
  creep_coefficient_scale: 1.056
track_database:
  radius_scale: 1.013
  cant_offset_mm: 3.5
  chainage_offset_m: 14.4
positioning:
  odometry_scale_error: -0.0061
  gnss_noise_m: 3.46
