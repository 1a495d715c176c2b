# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 9
name: g3031_009
seed: 1428373415
speed_profile:
- chainage_m: 0
  speed_mps: 34.04
- chainage_m: 787.3
  speed_mps: 34.04
- chainage_m: 1196.2
  speed_mps: 15.97
track:
  geo_origin:
    lat_deg: 55.95291
    lon_deg: -3.46238
    heading_deg: 287.4
  sections:
  - kind: straight
    length_m: 718.9
  - kind: transition
    length_m: 53.1
  - kind: curve
    length_m: 386.6
    radius_m: 759.4
    cant_mm: 100.0
    direction: left
  - kind: transition
    length_m: 53.1
  - kind: straight
    length_m: 43.7
  - kind: transition
    length_m: 100.4
  - kind: curve
    length_m: 347.0
    radius_m: 3018.0
    cant_mm: 35.0
    direction: left
  - kind: transition
    length_m: 100.4
  - kind: straight
    length_m: 75.6
  - kind: transition
    length_m: 78.5
  - kind: curve
    length_m: 366.8
    radius_m: 1035.4
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 78.5
  - kind: straight
    length_m: 159.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 683.7
    end_m: 705.1
    condition: very_low
  - start_m: 839.5
    end_m: 864.6
    condition: very_low
  - start_m: 1034.6
    end_m: 1106.7
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.94
truth:
  vehicle: vehicles/g3031_009.yaml
  creep_coefficient_scale: 1.091
track_database:
  radius_scale: 1.045
  cant_offset_mm: -2.2
  chainage_offset_m: 2.6
positioning:
  odometry_scale_error: -0.0135
  gnss_noise_m: 2.53
