# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 22
name: g719_022
seed: 995493662
speed_mps: 27.53
track:
  geo_origin:
    lat_deg: 54.27444
    lon_deg: -2.67246
    heading_deg: 149.5
  sections:
  - kind: straight
    length_m: 714.5
  - kind: transition
    length_m: 82.2
  - kind: curve
    length_m: 195.6
    radius_m: 1265.8
    cant_mm: 40.0
    direction: left
  - kind: transition
    length_m: 82.2
  - kind: straight
    length_m: 229.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 725.3
    end_m: 920.8
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.35
truth:
  vehicle: vehicles/g719_022.yaml
  creep_coefficient_scale: 1.159
track_database:
  radius_scale: 0.988
  cant_offset_mm: 3.1
  chainage_offset_m: -11.2
positioning:
  odometry_scale_error: 0.0053
  gnss_noise_m: 3.71
