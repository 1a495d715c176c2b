# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 58
name: g4242_058
seed: 1207517407
speed_mps: 43.2
track:
  geo_origin:
    lat_deg: 53.25216
    lon_deg: -0.3721
    heading_deg: 88.9
  sections:
  - kind: straight
    length_m: 754.3
  - kind: transition
    length_m: 66.9
  - kind: curve
    length_m: 155.5
    radius_m: 1704.1
    cant_mm: 115.0
    direction: right
  - kind: transition
    length_m: 66.9
  - kind: straight
    length_m: 226.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 632.6
    end_m: 691.0
    condition: very_low
  - start_m: 782.8
    end_m: 863.2
    condition: low
  - start_m: 924.5
    end_m: 1047.2
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.52
truth:
  vehicle: vehicles/g4242_058.yaml
  creep_coefficient_scale: 0.899
track_database:
  radius_scale: 1.022
  cant_offset_mm: -11.8
  chainage_offset_m: 22.0
positioning:
  odometry_scale_error: 0.012
  gnss_noise_m: 2.24
