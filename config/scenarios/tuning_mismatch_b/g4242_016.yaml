# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 16
name: g4242_016
seed: 987616429
speed_mps: 49.19
track:
  geo_origin:
    lat_deg: 55.59711
    lon_deg: -3.37424
    heading_deg: 240.5
  sections:
  - kind: straight
    length_m: 656.1
  - kind: transition
    length_m: 95.5
  - kind: curve
    length_m: 366.4
    radius_m: 2961.7
    cant_mm: 90.0
    direction: left
  - kind: transition
    length_m: 95.5
  - kind: straight
    length_m: 62.1
  - kind: transition
    length_m: 76.6
  - kind: curve
    length_m: 254.8
    radius_m: 3938.2
    cant_mm: 55.0
    direction: right
  - kind: transition
    length_m: 76.6
  - kind: straight
    length_m: 263.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1301.4
    end_m: 1358.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.64
truth:
  vehicle: vehicles/g4242_016.yaml
  creep_coefficient_scale: 0.921
track_database:
  radius_scale: 1.063
  cant_offset_mm: 1.5
  chainage_offset_m: -6.4
positioning:
  odometry_scale_error: -0.0137
  gnss_noise_m: 2.14
