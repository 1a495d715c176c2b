# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 48
name: g2026_048
seed: 1355285810
speed_mps: 24.15
track:
  geo_origin:
    lat_deg: 52.50002
    lon_deg: -0.64601
    heading_deg: 195.4
  sections:
  - kind: straight
    length_m: 675.1
  - kind: transition
    length_m: 60.3
  - kind: curve
    length_m: 319.8
    radius_m: 702.8
    cant_mm: 85.0
    direction: left
  - kind: transition
    length_m: 60.3
  - kind: straight
    length_m: 298.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 600.4
    end_m: 686.0
    condition: very_low
  - start_m: 1212.3
    end_m: 1337.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.0
truth:
  vehicle: vehicles/g2026_048.yaml
  creep_coefficient_scale: 0.925
track_database:
  radius_scale: 1.019
  cant_offset_mm: -8.3
  chainage_offset_m: 11.3
positioning:
  odometry_scale_error: 0.0111
  gnss_noise_m: 4.1
