# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 36
name: g4242_036
seed: 1987270019
speed_mps: 41.53
track:
  geo_origin:
    lat_deg: 55.87731
    lon_deg: -0.61095
    heading_deg: 195.7
  sections:
  - kind: straight
    length_m: 699.0
  - kind: transition
    length_m: 75.5
  - kind: curve
    length_m: 374.2
    radius_m: 1721.2
    cant_mm: 110.0
    direction: right
  - kind: transition
    length_m: 75.5
  - kind: straight
    length_m: 60.5
  - kind: transition
    length_m: 75.2
  - kind: curve
    length_m: 187.6
    radius_m: 2842.4
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 75.2
  - kind: straight
    length_m: 62.9
  - kind: transition
    length_m: 111.0
  - kind: curve
    length_m: 240.4
    radius_m: 3295.3
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 111.0
  - kind: straight
    length_m: 164.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 959.8
    end_m: 996.1
    condition: very_low
  - start_m: 1422.1
    end_m: 1490.6
    condition: low
  - start_m: 1980.3
    end_m: 2126.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.56
truth:
  vehicle: vehicles/g4242_036.yaml
  creep_coefficient_scale: 1.038
track_database:
  radius_scale: 0.956
  cant_offset_mm: -5.4
  chainage_offset_m: 22.1
positioning:
  odometry_scale_error: -0.0088
  gnss_noise_m: 3.08
