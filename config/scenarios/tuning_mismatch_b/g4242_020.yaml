# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 20
name: g4242_020
seed: 1883382451
speed_mps: 16.28
track:
  geo_origin:
    lat_deg: 51.58187
    lon_deg: 0.06146
    heading_deg: 93.6
  sections:
  - kind: straight
    length_m: 724.2
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 393.6
    radius_m: 505.0
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 283.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 839.9
    end_m: 952.2
    condition: very_low
  - start_m: 1016.3
    end_m: 1092.4
    condition: very_low
  - start_m: 1244.9
    end_m: 1419.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.27
truth:
  vehicle: vehicles/g4242_020.yaml
  creep_coefficient_scale: 0.835
track_database:
  radius_scale: 1.047
  cant_offset_mm: -4.9
  chainage_offset_m: 4.4
positioning:
  odometry_scale_error: 0.007
  gnss_noise_m: 3.75
