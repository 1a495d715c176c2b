# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 49
name: g4242_049
seed: 690642133
speed_mps: 17.92
track:
  geo_origin:
    lat_deg: 51.8227
    lon_deg: -0.38179
    heading_deg: 158.1
  sections:
  - kind: straight
    length_m: 737.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 353.2
    radius_m: 1291.1
    cant_mm: 20.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 69.4
  - kind: transition
    length_m: 40.2
  - kind: curve
    length_m: 378.0
    radius_m: 985.2
    cant_mm: 50.0
    direction: right
  - kind: transition
    length_m: 40.2
  - kind: straight
    length_m: 167.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 646.8
    end_m: 807.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.85
truth:
  vehicle: vehicles/g4242_049.yaml
  creep_coefficient_scale: 1.138
track_database:
  radius_scale: 0.978
  cant_offset_mm: 6.2
  chainage_offset_m: -24.8
positioning:
  odometry_scale_error: 0.0114
  gnss_noise_m: 2.09
