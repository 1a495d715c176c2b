# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 14
name: g719_014
seed: 640883318
speed_mps: 53.17
track:
  geo_origin:
    lat_deg: 50.86581
    lon_deg: -1.67333
    heading_deg: 86.5
  sections:
  - kind: straight
    length_m: 783.3
  - kind: transition
    length_m: 157.0
  - kind: curve
    length_m: 351.6
    radius_m: 3203.3
    cant_mm: 70.0
    direction: right
  - kind: transition
    length_m: 157.0
  - kind: straight
    length_m: 43.3
  - kind: transition
    length_m: 124.6
  - kind: curve
    length_m: 336.0
    radius_m: 1587.1
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 124.6
  - kind: straight
    length_m: 165.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 749.4
    end_m: 897.0
    condition: low
  - start_m: 1693.9
    end_m: 1746.2
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.33
truth:
  vehicle: vehicles/g719_014.yaml
  creep_coefficient_scale: 0.936
track_database:
  radius_scale: 0.926
  cant_offset_mm: -10.9
  chainage_offset_m: -0.2
positioning:
  odometry_scale_error: 0.01
  gnss_noise_m: 4.18
