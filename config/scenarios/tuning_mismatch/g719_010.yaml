# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 10
name: g719_010
seed: 687623532
speed_mps: 47.84
track:
  geo_origin:
    lat_deg: 50.00794
    lon_deg: -1.90276
    heading_deg: 49.0
  sections:
  - kind: straight
    length_m: 698.3
  - kind: transition
    length_m: 118.5
  - kind: curve
    length_m: 373.4
    radius_m: 1859.0
    cant_mm: 145.0
    direction: right
  - kind: transition
    length_m: 118.5
  - kind: straight
    length_m: 52.1
  - kind: transition
    length_m: 125.2
  - kind: curve
    length_m: 399.3
    radius_m: 1769.9
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 125.2
  - kind: straight
    length_m: 70.2
  - kind: transition
    length_m: 84.0
  - kind: curve
    length_m: 159.8
    radius_m: 2413.8
    cant_mm: 135.0
    direction: right
  - kind: transition
    length_m: 84.0
  - kind: straight
    length_m: 215.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 2092.1
    end_m: 2126.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.42
truth:
  vehicle: vehicles/g719_010.yaml
  creep_coefficient_scale: 0.893
track_database:
  radius_scale: 1.016
  cant_offset_mm: -5.5
  chainage_offset_m: -19.0
positioning:
  odometry_scale_error: -0.0074
  gnss_noise_m: 3.63
