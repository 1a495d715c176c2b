# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 5
name: g2026_005
seed: 1466725511
speed_mps: 17.46
track:
  geo_origin:
    lat_deg: 51.54298
    lon_deg: -3.79767
    heading_deg: 273.7
  sections:
  - kind: straight
    length_m: 664.4
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 190.1
    radius_m: 494.2
    cant_mm: 45.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 54.9
  - kind: transition
    length_m: 47.7
  - kind: curve
    length_m: 366.7
    radius_m: 557.5
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 47.7
  - kind: straight
    length_m: 155.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1150.7
    end_m: 1340.2
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.19
truth:
  vehicle: vehicles/g2026_005.yaml
  creep_coefficient_scale: 0.846
track_database:
  radius_scale: 0.986
  cant_offset_mm: 8.4
  chainage_offset_m: 17.7
positioning:
  odometry_scale_error: -0.0093
  gnss_noise_m: 3.43
