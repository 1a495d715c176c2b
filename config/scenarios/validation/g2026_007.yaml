# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 7
name: g2026_007
seed: 1258410088
speed_mps: 49.68
track:
  geo_origin:
    lat_deg: 55.34441
    lon_deg: -3.97167
    heading_deg: 119.1
  sections:
  - kind: straight
    length_m: 650.9
  - kind: transition
    length_m: 116.8
  - kind: curve
    length_m: 275.5
    radius_m: 2472.6
    cant_mm: 105.0
    direction: right
  - kind: transition
    length_m: 116.8
  - kind: straight
    length_m: 79.9
  - kind: transition
    length_m: 93.7
  - kind: curve
    length_m: 323.1
    radius_m: 3911.8
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 93.7
  - kind: straight
    length_m: 70.7
  - kind: transition
    length_m: 122.5
  - kind: curve
    length_m: 266.1
    radius_m: 2357.7
    cant_mm: 115.0
    direction: right
  - kind: transition
    length_m: 122.5
  - kind: straight
    length_m: 213.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 922.4
    end_m: 1090.1
    condition: very_low
  - start_m: 1251.4
    end_m: 1274.9
    condition: low
  - start_m: 1597.6
    end_m: 1712.6
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.92
truth:
  vehicle: vehicles/g2026_007.yaml
  creep_coefficient_scale: 0.846
track_database:
  radius_scale: 1.032
  cant_offset_mm: -11.1
  chainage_offset_m: -4.1
positioning:
  odometry_scale_error: 0.015
  gnss_noise_m: 3.33
