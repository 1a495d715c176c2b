# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 56
name: g4242_056
seed: 899342510
speed_mps: 53.25
track:
  geo_origin:
    lat_deg: 51.04702
    lon_deg: -0.01028
    heading_deg: 223.5
  sections:
  - kind: straight
    length_m: 745.8
  - kind: transition
    length_m: 102.4
  - kind: curve
    length_m: 169.8
    radius_m: 1441.1
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 102.4
  - kind: straight
    length_m: 267.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 657.5
    end_m: 812.5
    condition: low
  - start_m: 1010.2
    end_m: 1177.5
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.95
truth:
  vehicle: vehicles/g4242_056.yaml
  creep_coefficient_scale: 1.088
track_database:
  radius_scale: 1.014
  cant_offset_mm: 1.4
  chainage_offset_m: -15.3
positioning:
  odometry_scale_error: 0.01
  gnss_noise_m: 4.98
