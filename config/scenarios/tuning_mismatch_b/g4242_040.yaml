# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 40
name: g4242_040
seed: 1843263164
speed_mps: 36.99
track:
  geo_origin:
    lat_deg: 50.05068
    lon_deg: -3.92863
    heading_deg: 353.8
  sections:
  - kind: straight
    length_m: 791.1
  - kind: transition
    length_m: 86.7
  - kind: curve
    length_m: 346.1
    radius_m: 3970.9
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 86.7
  - kind: straight
    length_m: 55.4
  - kind: transition
    length_m: 69.3
  - kind: curve
    length_m: 257.1
    radius_m: 2912.0
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 69.3
  - kind: straight
    length_m: 60.5
  - kind: transition
    length_m: 60.6
  - kind: curve
    length_m: 372.8
    radius_m: 1241.7
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 60.6
  - kind: straight
    length_m: 256.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.63
truth:
  vehicle: vehicles/g4242_040.yaml
  creep_coefficient_scale: 1.009
track_database:
  radius_scale: 0.973
  cant_offset_mm: 4.9
  chainage_offset_m: 15.2
positioning:
  odometry_scale_error: 0.0123
  gnss_noise_m: 4.01
