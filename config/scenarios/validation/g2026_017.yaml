# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 17
name: g2026_017
seed: 726705914
speed_mps: 49.57
track:
  geo_origin:
    lat_deg: 55.75853
    lon_deg: -1.71896
    heading_deg: 41.3
  sections:
  - kind: straight
    length_m: 763.0
  - kind: transition
    length_m: 138.0
  - kind: curve
    length_m: 159.7
    radius_m: 3641.5
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 138.0
  - kind: straight
    length_m: 52.2
  - kind: transition
    length_m: 110.6
  - kind: curve
    length_m: 251.2
    radius_m: 2538.9
    cant_mm: 95.0
    direction: right
  - kind: transition
    length_m: 110.6
  - kind: straight
    length_m: 288.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 990.1
    end_m: 1157.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.65
truth:
  vehicle: vehicles/g2026_017.yaml
  creep_coefficient_scale: 0.986
track_database:
  radius_scale: 0.937
  cant_offset_mm: 8.1
  chainage_offset_m: 17.6
positioning:
  odometry_scale_error: -0.0134
  gnss_noise_m: 4.67
