# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 28
name: g2026_028
seed: 521279042
speed_mps: 46.73
track:
  geo_origin:
    lat_deg: 51.68224
    lon_deg: -1.63398
    heading_deg: 163.9
  sections:
  - kind: straight
    length_m: 691.6
  - kind: transition
    length_m: 95.4
  - kind: curve
    length_m: 181.1
    radius_m: 2085.9
    cant_mm: 110.0
    direction: right
  - kind: transition
    length_m: 95.4
  - kind: straight
    length_m: 267.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 738.5
    end_m: 844.9
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.51
truth:
  vehicle: vehicles/g2026_028.yaml
  creep_coefficient_scale: 0.9
track_database:
  radius_scale: 0.954
  cant_offset_mm: 4.7
  chainage_offset_m: 7.6
positioning:
  odometry_scale_error: 0.0115
  gnss_noise_m: 4.16
