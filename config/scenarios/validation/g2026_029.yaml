# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 29
name: g2026_029
seed: 362010427
speed_mps: 26.13
track:
  geo_origin:
    lat_deg: 55.0173
    lon_deg: -2.58732
    heading_deg: 71.5
  sections:
  - kind: straight
    length_m: 782.4
  - kind: transition
    length_m: 68.0
  - kind: curve
    length_m: 213.9
    radius_m: 892.0
    cant_mm: 105.0
    direction: left
  - kind: transition
    length_m: 68.0
  - kind: straight
    length_m: 47.9
  - kind: transition
    length_m: 44.3
  - kind: curve
    length_m: 262.9
    radius_m: 1326.4
    cant_mm: 45.0
    direction: right
  - kind: transition
    length_m: 44.3
  - kind: straight
    length_m: 63.4
  - kind: transition
    length_m: 72.6
  - kind: curve
    length_m: 291.1
    radius_m: 1602.2
    cant_mm: 60.0
    direction: left
  - kind: transition
    length_m: 72.6
  - kind: straight
    length_m: 237.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 808.1
    end_m: 926.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.45
truth:
  vehicle: vehicles/g2026_029.yaml
  creep_coefficient_scale: 0.913
track_database:
  radius_scale: 1.036
  cant_offset_mm: 9.9
  chainage_offset_m: 0.1
positioning:
  odometry_scale_error: 0.0084
  gnss_noise_m: 3.94
