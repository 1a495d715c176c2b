# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 7
name: g4242_007
seed: 320941767
speed_mps: 24.55
track:
  geo_origin:
    lat_deg: 52.80637
    lon_deg: -1.68048
    heading_deg: 331.5
  sections:
  - kind: straight
    length_m: 702.9
  - kind: transition
    length_m: 68.8
  - kind: curve
    length_m: 179.6
    radius_m: 606.4
    cant_mm: 90.0
    direction: left
  - kind: transition
    length_m: 68.8
  - kind: straight
    length_m: 56.7
  - kind: transition
    length_m: 46.7
  - kind: curve
    length_m: 206.6
    radius_m: 902.8
    cant_mm: 50.0
    direction: right
  - kind: transition
    length_m: 46.7
  - kind: straight
    length_m: 165.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1029.7
    end_m: 1120.9
    condition: very_low
  - start_m: 1337.7
    end_m: 1386.5
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.45
truth:
  vehicle: vehicles/g4242_007.yaml
  creep_coefficient_scale: 0.952
track_database:
  radius_scale: 0.955
  cant_offset_mm: 1.1
  chainage_offset_m: -20.3
positioning:
  odometry_scale_error: -0.0134
  gnss_noise_m: 2.62
