# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 30
name: g4242_030
seed: 886327596
speed_mps: 31.08
track:
  geo_origin:
    lat_deg: 53.54216
    lon_deg: 0.3827
    heading_deg: 329.2
  sections:
  - kind: straight
    length_m: 664.2
  - kind: transition
    length_m: 85.0
  - kind: curve
    length_m: 299.1
    radius_m: 2095.7
    cant_mm: 70.0
    direction: left
  - kind: transition
    length_m: 85.0
  - kind: straight
    length_m: 56.2
  - kind: transition
    length_m: 60.0
  - kind: curve
    length_m: 248.2
    radius_m: 608.4
    cant_mm: 105.0
    direction: left
  - kind: transition
    length_m: 60.0
  - kind: straight
    length_m: 190.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 729.0
    end_m: 757.0
    condition: low
  - start_m: 967.6
    end_m: 1060.2
    condition: very_low
  - start_m: 1287.1
    end_m: 1320.1
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.14
truth:
  vehicle: vehicles/g4242_030.yaml
  creep_coefficient_scale: 1.103
track_database:
  radius_scale: 1.05
  cant_offset_mm: 11.2
  chainage_offset_m: 5.0
positioning:
  odometry_scale_error: 0.0074
  gnss_noise_m: 3.07
