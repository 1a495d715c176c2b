# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 27
name: g4242_027
seed: 991779613
speed_mps: 19.4
track:
  geo_origin:
    lat_deg: 53.54526
    lon_deg: 0.09774
    heading_deg: 96.6
  sections:
  - kind: straight
    length_m: 738.0
  - kind: transition
    length_m: 50.6
  - kind: curve
    length_m: 283.7
    radius_m: 3099.4
    cant_mm: 15.0
    direction: left
  - kind: transition
    length_m: 50.6
  - kind: straight
    length_m: 48.5
  - kind: transition
    length_m: 42.2
  - kind: curve
    length_m: 170.1
    radius_m: 314.4
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 42.2
  - kind: straight
    length_m: 46.4
  - kind: transition
    length_m: 42.6
  - kind: curve
    length_m: 152.5
    radius_m: 650.6
    cant_mm: 85.0
    direction: right
  - kind: transition
    length_m: 42.6
  - kind: straight
    length_m: 216.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 975.0
    end_m: 1050.5
    condition: very_low
  - start_m: 1302.0
    end_m: 1429.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.78
truth:
  vehicle: vehicles/g4242_027.yaml
  creep_coefficient_scale: 1.089
track_database:
  radius_scale: 0.935
  cant_offset_mm: 2.9
  chainage_offset_m: 1.6
positioning:
  odometry_scale_error: -0.0129
  gnss_noise_m: 4.12
