# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 8
name: g4242_008
seed: 606464491
speed_mps: 44.24
track:
  geo_origin:
    lat_deg: 53.12234
    lon_deg: -0.60924
    heading_deg: 184.1
  sections:
  - kind: straight
    length_m: 675.0
  - kind: transition
    length_m: 106.2
  - kind: curve
    length_m: 183.4
    radius_m: 2268.3
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 106.2
  - kind: straight
    length_m: 50.0
  - kind: transition
    length_m: 86.4
  - kind: curve
    length_m: 336.0
    radius_m: 1299.6
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 86.4
  - kind: straight
    length_m: 151.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1212.6
    end_m: 1363.5
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.14
truth:
  vehicle: vehicles/g4242_008.yaml
  creep_coefficient_scale: 1.097
track_database:
  radius_scale: 1.014
  cant_offset_mm: -4.3
  chainage_offset_m: 1.9
positioning:
  odometry_scale_error: -0.011
  gnss_noise_m: 4.8
