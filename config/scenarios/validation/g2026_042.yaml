# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 42
name: g2026_042
seed: 651328663
speed_mps: 47.85
track:
  geo_origin:
    lat_deg: 51.19532
    lon_deg: 0.04565
    heading_deg: 257.4
  sections:
  - kind: straight
    length_m: 740.1
  - kind: transition
    length_m: 102.0
  - kind: curve
    length_m: 218.2
    radius_m: 1459.5
    cant_mm: 115.0
    direction: left
  - kind: transition
    length_m: 102.0
  - kind: straight
    length_m: 77.9
  - kind: transition
    length_m: 76.2
  - kind: curve
    length_m: 197.6
    radius_m: 1374.8
    cant_mm: 135.0
    direction: right
  - kind: transition
    length_m: 76.2
  - kind: straight
    length_m: 248.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 675.5
    end_m: 854.2
    condition: very_low
  - start_m: 1257.3
    end_m: 1311.4
    condition: low
  - start_m: 1405.8
    end_m: 1565.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.56
truth:
  vehicle: vehicles/g2026_042.yaml
  creep_coefficient_scale: 1.1
track_database:
  radius_scale: 1.064
  cant_offset_mm: 9.9
  chainage_offset_m: -3.1
positioning:
  odometry_scale_error: -0.0066
  gnss_noise_m: 3.97
