# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 27
name: g2026_027
seed: 1730853336
speed_mps: 46.83
track:
  geo_origin:
    lat_deg: 50.73683
    lon_deg: -3.66969
    heading_deg: 175.9
  sections:
  - kind: straight
    length_m: 707.1
  - kind: transition
    length_m: 127.2
  - kind: curve
    length_m: 299.1
    radius_m: 1234.0
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 127.2
  - kind: straight
    length_m: 67.5
  - kind: transition
    length_m: 97.2
  - kind: curve
    length_m: 381.6
    radius_m: 2976.8
    cant_mm: 65.0
    direction: right
  - kind: transition
    length_m: 97.2
  - kind: straight
    length_m: 218.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 834.2
    end_m: 1032.1
    condition: low
  - start_m: 1812.0
    end_m: 1941.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.41
truth:
  vehicle: vehicles/g2026_027.yaml
  creep_coefficient_scale: 1.133
track_database:
  radius_scale: 0.989
  cant_offset_mm: -1.1
  chainage_offset_m: 8.8
positioning:
  odometry_scale_error: -0.0068
  gnss_noise_m: 3.52
