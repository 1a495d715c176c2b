# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 9
name: g2026_009
seed: 1073762685
speed_mps: 48.85
track:
  geo_origin:
    lat_deg: 54.10096
    lon_deg: 0.40639
    heading_deg: 288.5
  sections:
  - kind: straight
    length_m: 785.2
  - kind: transition
    length_m: 106.1
  - kind: curve
    length_m: 242.6
    radius_m: 1381.0
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 106.1
  - kind: straight
    length_m: 155.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 605.5
    end_m: 776.3
    condition: very_low
  - start_m: 881.8
    end_m: 989.9
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.37
truth:
  vehicle: vehicles/g2026_009.yaml
  creep_coefficient_scale: 1.138
track_database:
  radius_scale: 1.001
  cant_offset_mm: -11.4
  chainage_offset_m: -14.3
positioning:
  odometry_scale_error: -0.0145
  gnss_noise_m: 3.45
