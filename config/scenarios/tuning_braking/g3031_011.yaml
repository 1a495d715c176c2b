# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 11
name: g3031_011
seed: 882867906
speed_profile:
- chainage_m: 0
  speed_mps: 49.7
- chainage_m: 719.4
  speed_mps: 49.7
- chainage_m: 1606.2
  speed_mps: 25.69
track:
  geo_origin:
    lat_deg: 52.63631
    lon_deg: -3.62395
    heading_deg: 207.1
  sections:
  - kind: straight
    length_m: 707.1
  - kind: transition
    length_m: 107.7
  - kind: curve
    length_m: 243.3
    radius_m: 4248.8
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 107.7
  - kind: straight
    length_m: 61.9
  - kind: transition
    length_m: 79.3
  - kind: curve
    length_m: 292.3
    radius_m: 1897.7
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 79.3
  - kind: straight
    length_m: 227.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 750.5
    end_m: 835.6
    condition: low
  - start_m: 1008.9
    end_m: 1179.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.55
truth:
  vehicle: vehicles/g3031_011.yaml
  creep_coefficient_scale: 1.17
track_database:
  radius_scale: 1.048
  cant_offset_mm: -11.9
  chainage_offset_m: -15.3
positioning:
  odometry_scale_error: 0.0058
  gnss_noise_m: 2.36
