# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 18
name: g2026_018
seed: 267698762
speed_mps: 28.67
track:
  geo_origin:
    lat_deg: 54.83351
    lon_deg: -1.14414
    heading_deg: 226.8
  sections:
  - kind: straight
    length_m: 743.6
  - kind: transition
    length_m: 59.8
  - kind: curve
    length_m: 304.8
    radius_m: 1608.9
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 59.8
  - kind: straight
    length_m: 238.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 742.6
    end_m: 941.1
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.9
truth:
  vehicle: vehicles/g2026_018.yaml
  creep_coefficient_scale: 0.878
track_database:
  radius_scale: 0.964
  cant_offset_mm: 7.4
  chainage_offset_m: -10.1
positioning:
  odometry_scale_error: 0.0149
  gnss_noise_m: 4.04
