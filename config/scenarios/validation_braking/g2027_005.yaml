# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 5
name: g2027_005
seed: 280301521
speed_profile:
- chainage_m: 0
  speed_mps: 38.4
- chainage_m: 970.8
  speed_mps: 38.4
- chainage_m: 1644.1
  speed_mps: 0
  dwell_s: 29.3
- chainage_m: 1762.1
  speed_mps: 11.64
track:
  geo_origin:
    lat_deg: 51.6339
    lon_deg: -1.28396
    heading_deg: 191.6
  sections:
  - kind: straight
    length_m: 692.6
  - kind: transition
    length_m: 60.9
  - kind: curve
    length_m: 276.7
    radius_m: 3344.8
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 60.9
  - kind: straight
    length_m: 75.9
  - kind: transition
    length_m: 79.7
  - kind: curve
    length_m: 276.7
    radius_m: 2080.0
    cant_mm: 95.0
    direction: right
  - kind: transition
    length_m: 79.7
  - kind: straight
    length_m: 169.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1006.8
    end_m: 1134.7
    condition: very_low
  - start_m: 1258.4
    end_m: 1344.9
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.57
truth:
  vehicle: vehicles/g2027_005.yaml
  creep_coefficient_scale: 1.098
track_database:
  radius_scale: 1.004
  cant_offset_mm: 5.6
  chainage_offset_m: 24.8
positioning:
  odometry_scale_error: 0.0115
  gnss_noise_m: 4.7
