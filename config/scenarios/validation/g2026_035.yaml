# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 35
name: g2026_035
seed: 1359565178
speed_mps: 15.81
track:
  geo_origin:
    lat_deg: 53.9775
    lon_deg: -3.86905
    heading_deg: 44.4
  sections:
  - kind: straight
    length_m: 745.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 379.7
    radius_m: 482.7
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 52.3
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 365.2
    radius_m: 509.8
    cant_mm: 50.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 224.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 655.9
    end_m: 844.9
    condition: very_low
  - start_m: 1292.0
    end_m: 1350.4
    condition: very_low
  - start_m: 1448.2
    end_m: 1606.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.19
truth:
  vehicle: vehicles/g2026_035.yaml
  creep_coefficient_scale: 0.898
track_database:
  radius_scale: 1.072
  cant_offset_mm: -9.0
  chainage_offset_m: 3.6
positioning:
  odometry_scale_error: 0.0137
  gnss_noise_m: 4.55
