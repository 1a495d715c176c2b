# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 45
name: g4242_045
seed: 1015060073
speed_mps: 45.16
track:
  geo_origin:
    lat_deg: 55.0565
    lon_deg: 0.53696
    heading_deg: 319.5
  sections:
  - kind: straight
    length_m: 729.5
  - kind: transition
    length_m: 115.6
  - kind: curve
    length_m: 288.5
    radius_m: 4304.1
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 115.6
  - kind: straight
    length_m: 190.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.89
truth:
  vehicle: vehicles/g4242_045.yaml
  creep_coefficient_scale: 0.844
track_database:
  radius_scale: 0.934
  cant_offset_mm: 11.6
  chainage_offset_m: 20.7
positioning:
  odometry_scale_error: -0.0087
  gnss_noise_m: 4.16
