# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 3
name: g4242_003
seed: 1093072921
speed_mps: 16.68
track:
  geo_origin:
    lat_deg: 54.79479
    lon_deg: -3.6504
    heading_deg: 245.8
  sections:
  - kind: straight
    length_m: 713.7
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 227.3
    radius_m: 576.4
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 161.2
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 776.9
    end_m: 924.2
    condition: very_low
  - start_m: 1061.2
    end_m: 1156.2
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.87
truth:
  vehicle: vehicles/g4242_003.yaml
  creep_coefficient_scale: 0.996
track_database:
  radius_scale: 1.068
  cant_offset_mm: -9.9
  chainage_offset_m: -2.8
positioning:
  odometry_scale_error: 0.0105
  gnss_noise_m: 2.9
