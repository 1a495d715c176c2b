# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 19
name: g4242_019
seed: 1162152909
speed_mps: 50.8
track:
  geo_origin:
    lat_deg: 50.52292
    lon_deg: -3.70625
    heading_deg: 339.2
  sections:
  - kind: straight
    length_m: 711.0
  - kind: transition
    length_m: 146.6
  - kind: curve
    length_m: 395.6
    radius_m: 2204.3
    cant_mm: 80.0
    direction: left
  - kind: transition
    length_m: 146.6
  - kind: straight
    length_m: 45.0
  - kind: transition
    length_m: 151.6
  - kind: curve
    length_m: 296.2
    radius_m: 2145.2
    cant_mm: 125.0
    direction: left
  - kind: transition
    length_m: 151.6
  - kind: straight
    length_m: 66.9
  - kind: transition
    length_m: 104.2
  - kind: curve
    length_m: 248.2
    radius_m: 4502.2
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 104.2
  - kind: straight
    length_m: 251.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1555.3
    end_m: 1648.3
    condition: low
  - start_m: 1965.9
    end_m: 2050.5
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.89
truth:
  vehicle: vehicles/g4242_019.yaml
  creep_coefficient_scale: 0.844
track_database:
  radius_scale: 0.93
  cant_offset_mm: -3.3
  chainage_offset_m: 11.2
positioning:
  odometry_scale_error: -0.0105
  gnss_noise_m: 3.57
