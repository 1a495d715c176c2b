# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 10
name: g2026_010
seed: 62549790
speed_mps: 18.28
track:
  geo_origin:
    lat_deg: 55.00964
    lon_deg: -2.90365
    heading_deg: 262.8
  sections:
  - kind: straight
    length_m: 681.1
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 200.4
    radius_m: 4723.4
    cant_mm: 5.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 275.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 742.7
    end_m: 837.8
    condition: low
  - start_m: 1056.4
    end_m: 1154.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.95
truth:
  vehicle: vehicles/g2026_010.yaml
  creep_coefficient_scale: 0.846
track_database:
  radius_scale: 1.013
  cant_offset_mm: -6.8
  chainage_offset_m: 7.7
positioning:
  odometry_scale_error: -0.0079
  gnss_noise_m: 2.82
