# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 3
name: g2026_003
seed: 1552253609
speed_mps: 40.54
track:
  geo_origin:
    lat_deg: 54.35134
    lon_deg: 0.847
    heading_deg: 305.2
  sections:
  - kind: straight
    length_m: 651.8
  - kind: transition
    length_m: 69.7
  - kind: curve
    length_m: 179.7
    radius_m: 1956.3
    cant_mm: 105.0
    direction: left
  - kind: transition
    length_m: 69.7
  - kind: straight
    length_m: 180.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 602.9
    end_m: 749.7
    condition: very_low
  - start_m: 812.3
    end_m: 960.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.79
truth:
  vehicle: vehicles/g2026_003.yaml
  creep_coefficient_scale: 1.02
track_database:
  radius_scale: 0.975
  cant_offset_mm: -10.8
  chainage_offset_m: 20.5
positioning:
  odometry_scale_error: 0.007
  gnss_noise_m: 3.67
