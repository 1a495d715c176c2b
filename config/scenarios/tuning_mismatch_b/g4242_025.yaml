# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 25
name: g4242_025
seed: 1929209166
speed_mps: 25.02
track:
  geo_origin:
    lat_deg: 50.69721
    lon_deg: -2.79368
    heading_deg: 302.5
  sections:
  - kind: straight
    length_m: 680.5
  - kind: transition
    length_m: 73.8
  - kind: curve
    length_m: 214.8
    radius_m: 2093.7
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 73.8
  - kind: straight
    length_m: 40.9
  - kind: transition
    length_m: 55.6
  - kind: curve
    length_m: 257.8
    radius_m: 2559.4
    cant_mm: 30.0
    direction: right
  - kind: transition
    length_m: 55.6
  - kind: straight
    length_m: 247.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 922.6
    end_m: 1013.9
    condition: low
  - start_m: 1284.9
    end_m: 1412.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.96
truth:
  vehicle: vehicles/g4242_025.yaml
  creep_coefficient_scale: 1.08
track_database:
  radius_scale: 0.956
  cant_offset_mm: 1.3
  chainage_offset_m: -16.6
positioning:
  odometry_scale_error: 0.0106
  gnss_noise_m: 4.67
