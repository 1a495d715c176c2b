# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 6
name: g4242_006
seed: 821068784
speed_mps: 43.45
track:
  geo_origin:
    lat_deg: 51.35885
    lon_deg: -0.69463
    heading_deg: 279.9
  sections:
  - kind: straight
    length_m: 765.7
  - kind: transition
    length_m: 116.1
  - kind: curve
    length_m: 362.6
    radius_m: 2186.4
    cant_mm: 105.0
    direction: left
  - kind: transition
    length_m: 116.1
  - kind: straight
    length_m: 248.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1034.4
    end_m: 1098.9
    condition: low
  - start_m: 1152.1
    end_m: 1177.0
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.65
truth:
  vehicle: vehicles/g4242_006.yaml
  creep_coefficient_scale: 1.142
track_database:
  radius_scale: 1.048
  cant_offset_mm: -2.0
  chainage_offset_m: 19.7
positioning:
  odometry_scale_error: -0.0127
  gnss_noise_m: 4.66
