# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 18
name: g4242_018
seed: 1015218667
speed_mps: 28.06
track:
  geo_origin:
    lat_deg: 53.49673
    lon_deg: -3.09236
    heading_deg: 188.2
  sections:
  - kind: straight
    length_m: 675.2
  - kind: transition
    length_m: 54.7
  - kind: curve
    length_m: 182.6
    radius_m: 2127.2
    cant_mm: 45.0
    direction: right
  - kind: transition
    length_m: 54.7
  - kind: straight
    length_m: 165.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 760.8
    end_m: 898.6
    condition: very_low
  - start_m: 970.4
    end_m: 993.2
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.25
truth:
  vehicle: vehicles/g4242_018.yaml
  creep_coefficient_scale: 1.106
track_database:
  radius_scale: 1.027
  cant_offset_mm: -7.5
  chainage_offset_m: 9.5
positioning:
  odometry_scale_error: 0.0057
  gnss_noise_m: 2.87
