# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 33
name: g2026_033
seed: 2061227164
speed_mps: 19.33
track:
  geo_origin:
    lat_deg: 53.773
    lon_deg: -1.53173
    heading_deg: 348.4
  sections:
  - kind: straight
    length_m: 751.1
  - kind: transition
    length_m: 57.3
  - kind: curve
    length_m: 241.6
    radius_m: 1929.4
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 57.3
  - kind: straight
    length_m: 48.0
  - kind: transition
    length_m: 44.1
  - kind: curve
    length_m: 190.1
    radius_m: 1378.8
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 44.1
  - kind: straight
    length_m: 217.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 949.7
    end_m: 1107.4
    condition: low
  - start_m: 1160.6
    end_m: 1268.8
    condition: very_low
  - start_m: 1552.9
    end_m: 1618.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.96
truth:
  vehicle: vehicles/g2026_033.yaml
  creep_coefficient_scale: 1.127
track_database:
  radius_scale: 0.929
  cant_offset_mm: 1.0
  chainage_offset_m: 18.8
positioning:
  odometry_scale_error: 0.0134
  gnss_noise_m: 4.24
