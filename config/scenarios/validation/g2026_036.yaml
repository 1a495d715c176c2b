# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 36
name: g2026_036
seed: 214958827
speed_mps: 53.23
track:
  geo_origin:
    lat_deg: 55.7173
    lon_deg: -1.96246
    heading_deg: 281.7
  sections:
  - kind: straight
    length_m: 692.6
  - kind: transition
    length_m: 146.8
  - kind: curve
    length_m: 201.7
    radius_m: 2977.9
    cant_mm: 80.0
    direction: right
  - kind: transition
    length_m: 146.8
  - kind: straight
    length_m: 79.2
  - kind: transition
    length_m: 92.8
  - kind: curve
    length_m: 249.5
    radius_m: 2851.2
    cant_mm: 70.0
    direction: right
  - kind: transition
    length_m: 92.8
  - kind: straight
    length_m: 42.7
  - kind: transition
    length_m: 154.2
  - kind: curve
    length_m: 163.4
    radius_m: 2192.2
    cant_mm: 85.0
    direction: left
  - kind: transition
    length_m: 154.2
  - kind: straight
    length_m: 192.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1767.1
    end_m: 1946.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.27
truth:
  vehicle: vehicles/g2026_036.yaml
  creep_coefficient_scale: 1.133
track_database:
  radius_scale: 0.92
  cant_offset_mm: 3.6
  chainage_offset_m: -22.9
positioning:
  odometry_scale_error: -0.0068
  gnss_noise_m: 4.79
