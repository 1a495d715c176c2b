# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 8
name: g3031_008
seed: 1297685298
speed_profile:
- chainage_m: 0
  speed_mps: 43.81
- chainage_m: 1590.3
  speed_mps: 43.81
- chainage_m: 2289.3
  speed_mps: 19.87
track:
  geo_origin:
    lat_deg: 53.30523
    lon_deg: 0.48313
    heading_deg: 269.5
  sections:
  - kind: straight
    length_m: 734.4
  - kind: transition
    length_m: 84.8
  - kind: curve
    length_m: 218.7
    radius_m: 3433.6
    cant_mm: 75.0
    direction: right
  - kind: transition
    length_m: 84.8
  - kind: straight
    length_m: 69.7
  - kind: transition
    length_m: 113.7
  - kind: curve
    length_m: 191.4
    radius_m: 1488.1
    cant_mm: 85.0
    direction: left
  - kind: transition
    length_m: 113.7
  - kind: straight
    length_m: 42.1
  - kind: transition
    length_m: 95.4
  - kind: curve
    length_m: 353.0
    radius_m: 4696.8
    cant_mm: 60.0
    direction: left
  - kind: transition
    length_m: 95.4
  - kind: straight
    length_m: 231.5
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1641.3
    end_m: 1828.2
    condition: low
  - start_m: 2145.8
    end_m: 2293.7
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.95
truth:
  vehicle: vehicles/g3031_008.yaml
  creep_coefficient_scale: 1.051
track_database:
  radius_scale: 1.076
  cant_offset_mm: 8.0
  chainage_offset_m: -22.6
positioning:
  odometry_scale_error: -0.0081
  gnss_noise_m: 2.59
