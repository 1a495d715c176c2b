# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 54
name: g2026_054
seed: 1840313804
speed_mps: 39.99
track:
  geo_origin:
    lat_deg: 52.86634
    lon_deg: -3.06759
    heading_deg: 62.0
  sections:
  - kind: straight
    length_m: 723.2
  - kind: transition
    length_m: 89.6
  - kind: curve
    length_m: 227.9
    radius_m: 832.8
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 89.6
  - kind: straight
    length_m: 218.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 653.8
    end_m: 769.2
    condition: low
  - start_m: 867.9
    end_m: 1065.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.07
truth:
  vehicle: vehicles/g2026_054.yaml
  creep_coefficient_scale: 1.097
track_database:
  radius_scale: 1.057
  cant_offset_mm: 7.4
  chainage_offset_m: 20.5
positioning:
  odometry_scale_error: -0.0104
  gnss_noise_m: 3.83
