# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 58
name: g2026_058
seed: 1775945988
speed_mps: 53.32
track:
  geo_origin:
    lat_deg: 53.91421
    lon_deg: 0.51076
    heading_deg: 203.0
  sections:
  - kind: straight
    length_m: 741.0
  - kind: transition
    length_m: 134.5
  - kind: curve
    length_m: 224.9
    radius_m: 1489.1
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 134.5
  - kind: straight
    length_m: 170.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1098.1
    end_m: 1294.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.04
truth:
  vehicle: vehicles/g2026_058.yaml
  creep_coefficient_scale: 0.994
track_database:
  radius_scale: 0.986
  cant_offset_mm: 11.2
  chainage_offset_m: 6.1
positioning:
  odometry_scale_error: 0.014
  gnss_noise_m: 3.04
