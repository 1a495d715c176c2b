# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 6
name: g719_006
seed: 673315744
speed_mps: 46.59
track:
  geo_origin:
    lat_deg: 53.12183
    lon_deg: 0.89695
    heading_deg: 357.1
  sections:
  - kind: straight
    length_m: 723.9
  - kind: transition
    length_m: 82.8
  - kind: curve
    length_m: 394.7
    radius_m: 4406.6
    cant_mm: 55.0
    direction: right
  - kind: transition
    length_m: 82.8
  - kind: straight
    length_m: 150.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 660.3
    end_m: 700.1
    condition: low
  - start_m: 995.7
    end_m: 1134.4
    condition: low
  - start_m: 1218.6
    end_m: 1306.1
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.07
truth:
  vehicle: vehicles/g719_006.yaml
  creep_coefficient_scale: 1.177
track_database:
  radius_scale: 0.977
  cant_offset_mm: 7.9
  chainage_offset_m: -16.0
positioning:
  odometry_scale_error: 0.0067
  gnss_noise_m: 4.83
