# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 26
name: g4242_026
seed: 257123729
speed_mps: 38.94
track:
  geo_origin:
    lat_deg: 50.58759
    lon_deg: 0.24601
    heading_deg: 182.0
  sections:
  - kind: straight
    length_m: 778.0
  - kind: transition
    length_m: 98.7
  - kind: curve
    length_m: 301.8
    radius_m: 3358.1
    cant_mm: 50.0
    direction: right
  - kind: transition
    length_m: 98.7
  - kind: straight
    length_m: 73.5
  - kind: transition
    length_m: 93.7
  - kind: curve
    length_m: 334.4
    radius_m: 2610.9
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 93.7
  - kind: straight
    length_m: 274.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 836.5
    end_m: 976.6
    condition: low
  - start_m: 1412.6
    end_m: 1601.5
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.83
truth:
  vehicle: vehicles/g4242_026.yaml
  creep_coefficient_scale: 0.839
track_database:
  radius_scale: 0.932
  cant_offset_mm: 5.1
  chainage_offset_m: -4.8
positioning:
  odometry_scale_error: -0.0128
  gnss_noise_m: 2.48
