# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 43
name: g4242_043
seed: 702325295
speed_mps: 35.97
track:
  geo_origin:
    lat_deg: 52.88676
    lon_deg: -0.62723
    heading_deg: 302.3
  sections:
  - kind: straight
    length_m: 792.3
  - kind: transition
    length_m: 107.6
  - kind: curve
    length_m: 166.2
    radius_m: 952.2
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 107.6
  - kind: straight
    length_m: 67.8
  - kind: transition
    length_m: 75.3
  - kind: curve
    length_m: 375.1
    radius_m: 1177.5
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 75.3
  - kind: straight
    length_m: 62.9
  - kind: transition
    length_m: 55.8
  - kind: curve
    length_m: 153.3
    radius_m: 1272.2
    cant_mm: 110.0
    direction: right
  - kind: transition
    length_m: 55.8
  - kind: straight
    length_m: 173.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1578.6
    end_m: 1720.1
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.09
truth:
  vehicle: vehicles/g4242_043.yaml
  creep_coefficient_scale: 1.109
track_database:
  radius_scale: 1.025
  cant_offset_mm: 10.5
  chainage_offset_m: 7.3
positioning:
  odometry_scale_error: 0.0084
  gnss_noise_m: 2.8
