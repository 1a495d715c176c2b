# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 18
name: g719_018
seed: 1725813640
speed_mps: 51.33
track:
  geo_origin:
    lat_deg: 50.15277
    lon_deg: -1.1751
    heading_deg: 236.2
  sections:
  - kind: straight
    length_m: 783.5
  - kind: transition
    length_m: 102.5
  - kind: curve
    length_m: 328.0
    radius_m: 1869.6
    cant_mm: 90.0
    direction: left
  - kind: transition
    length_m: 102.5
  - kind: straight
    length_m: 254.5
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 820.1
    end_m: 976.8
    condition: low
  - start_m: 1139.7
    end_m: 1172.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.41
truth:
  vehicle: vehicles/g719_018.yaml
  creep_coefficient_scale: 0.935
track_database:
  radius_scale: 1.039
  cant_offset_mm: -11.0
  chainage_offset_m: 0.3
positioning:
  odometry_scale_error: 0.0098
  gnss_noise_m: 2.03
