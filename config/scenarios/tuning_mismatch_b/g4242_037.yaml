# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 37
name: g4242_037
seed: 165730355
speed_mps: 51.86
track:
  geo_origin:
    lat_deg: 51.71407
    lon_deg: 0.71412
    heading_deg: 8.6
  sections:
  - kind: straight
    length_m: 667.1
  - kind: transition
    length_m: 128.3
  - kind: curve
    length_m: 252.6
    radius_m: 2613.3
    cant_mm: 120.0
    direction: right
  - kind: transition
    length_m: 128.3
  - kind: straight
    length_m: 233.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 930.2
    end_m: 1012.9
    condition: low
  - start_m: 1225.1
    end_m: 1365.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.8
truth:
  vehicle: vehicles/g4242_037.yaml
  creep_coefficient_scale: 0.936
track_database:
  radius_scale: 1.075
  cant_offset_mm: -1.3
  chainage_offset_m: -23.0
positioning:
  odometry_scale_error: 0.0118
  gnss_noise_m: 3.77
