# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 11
name: g2026_011
seed: 1608926665
speed_mps: 16.24
track:
  geo_origin:
    lat_deg: 54.47872
    lon_deg: -2.41708
    heading_deg: 176.9
  sections:
  - kind: straight
    length_m: 722.0
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 223.8
    radius_m: 1809.0
    cant_mm: 10.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 76.4
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 195.8
    radius_m: 531.0
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 61.0
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 258.7
    radius_m: 3054.1
    cant_mm: 10.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 166.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1529.4
    end_m: 1556.2
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.85
truth:
  vehicle: vehicles/g2026_011.yaml
  creep_coefficient_scale: 0.85
track_database:
  radius_scale: 0.958
  cant_offset_mm: -6.0
  chainage_offset_m: -16.9
positioning:
  odometry_scale_error: 0.0054
  gnss_noise_m: 3.56
