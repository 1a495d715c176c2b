# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 2
name: g4242_002
seed: 490572140
speed_mps: 18.63
track:
  geo_origin:
    lat_deg: 52.68171
    lon_deg: -3.63858
    heading_deg: 189.4
  sections:
  - kind: straight
    length_m: 664.2
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 252.2
    radius_m: 1156.1
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 229.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 648.6
    end_m: 819.0
    condition: very_low
  - start_m: 1075.9
    end_m: 1123.1
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.77
truth:
  vehicle: vehicles/g4242_002.yaml
  creep_coefficient_scale: 1.119
track_database:
  radius_scale: 0.954
  cant_offset_mm: -8.5
  chainage_offset_m: -9.9
positioning:
  odometry_scale_error: 0.0122
  gnss_noise_m: 3.24
