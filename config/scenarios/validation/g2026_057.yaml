# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 57
name: g2026_057
seed: 772898988
speed_mps: 39.62
track:
  geo_origin:
    lat_deg: 50.04228
    lon_deg: -3.58562
    heading_deg: 131.8
  sections:
  - kind: straight
    length_m: 717.3
  - kind: transition
    length_m: 69.4
  - kind: curve
    length_m: 338.9
    radius_m: 4589.6
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 69.4
  - kind: straight
    length_m: 201.4
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 604.3
    end_m: 733.4
    condition: very_low
  - start_m: 840.0
    end_m: 967.2
    condition: low
  - start_m: 1104.2
    end_m: 1151.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.32
truth:
  vehicle: vehicles/g2026_057.yaml
  creep_coefficient_scale: 0.878
track_database:
  radius_scale: 0.946
  cant_offset_mm: -6.5
  chainage_offset_m: 7.3
positioning:
  odometry_scale_error: -0.0093
  gnss_noise_m: 3.58
