# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 31
name: g4242_031
seed: 988889012
speed_mps: 19.18
track:
  geo_origin:
    lat_deg: 53.85095
    lon_deg: -2.4282
    heading_deg: 337.1
  sections:
  - kind: straight
    length_m: 694.5
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 151.1
    radius_m: 3649.5
    cant_mm: 10.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 53.9
  - kind: transition
    length_m: 49.7
  - kind: curve
    length_m: 262.1
    radius_m: 2574.2
    cant_mm: 20.0
    direction: right
  - kind: transition
    length_m: 49.7
  - kind: straight
    length_m: 272.1
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 813.5
    end_m: 995.5
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.75
truth:
  vehicle: vehicles/g4242_031.yaml
  creep_coefficient_scale: 0.904
track_database:
  radius_scale: 0.945
  cant_offset_mm: 6.8
  chainage_offset_m: -24.2
positioning:
  odometry_scale_error: 0.0063
  gnss_noise_m: 3.51
