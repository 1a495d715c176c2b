# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 54
name: g4242_054
seed: 1235307155
speed_mps: 30.76
track:
  geo_origin:
    lat_deg: 54.04312
    lon_deg: -1.0065
    heading_deg: 325.4
  sections:
  - kind: straight
    length_m: 762.9
  - kind: transition
    length_m: 59.7
  - kind: curve
    length_m: 296.6
    radius_m: 1332.8
    cant_mm: 80.0
    direction: left
  - kind: transition
    length_m: 59.7
  - kind: straight
    length_m: 270.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1008.3
    end_m: 1185.1
    condition: very_low
  - start_m: 1283.0
    end_m: 1317.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.71
truth:
  vehicle: vehicles/g4242_054.yaml
  creep_coefficient_scale: 1.151
track_database:
  radius_scale: 1.008
  cant_offset_mm: -0.3
  chainage_offset_m: 17.5
positioning:
  odometry_scale_error: -0.0071
  gnss_noise_m: 2.24
