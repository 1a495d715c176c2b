# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 9
name: g4242_009
seed: 1379804031
speed_mps: 54.77
track:
  geo_origin:
    lat_deg: 54.12318
    lon_deg: -0.24761
    heading_deg: 345.3
  sections:
  - kind: straight
    length_m: 795.8
  - kind: transition
    length_m: 95.8
  - kind: curve
    length_m: 303.5
    radius_m: 4805.4
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 95.8
  - kind: straight
    length_m: 61.4
  - kind: transition
    length_m: 96.6
  - kind: curve
    length_m: 360.0
    radius_m: 4517.2
    cant_mm: 85.0
    direction: left
  - kind: transition
    length_m: 96.6
  - kind: straight
    length_m: 55.4
  - kind: transition
    length_m: 86.0
  - kind: curve
    length_m: 265.8
    radius_m: 4210.8
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 86.0
  - kind: straight
    length_m: 153.2
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 608.7
    end_m: 759.6
    condition: low
  - start_m: 2058.0
    end_m: 2256.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.22
truth:
  vehicle: vehicles/g4242_009.yaml
  creep_coefficient_scale: 1.152
track_database:
  radius_scale: 0.965
  cant_offset_mm: -11.8
  chainage_offset_m: 18.1
positioning:
  odometry_scale_error: 0.0102
  gnss_noise_m: 3.34
