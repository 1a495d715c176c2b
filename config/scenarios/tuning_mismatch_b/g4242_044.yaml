# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 44
name: g4242_044
seed: 630912836
speed_mps: 38.16
track:
  geo_origin:
    lat_deg: 52.16312
    lon_deg: -0.89543
    heading_deg: 6.0
  sections:
  - kind: straight
    length_m: 682.1
  - kind: transition
    length_m: 77.4
  - kind: curve
    length_m: 295.6
    radius_m: 882.9
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 77.4
  - kind: straight
    length_m: 47.9
  - kind: transition
    length_m: 95.2
  - kind: curve
    length_m: 275.5
    radius_m: 1292.0
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 95.2
  - kind: straight
    length_m: 268.4
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1609.3
    end_m: 1778.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.88
truth:
  vehicle: vehicles/g4242_044.yaml
  creep_coefficient_scale: 1.163
track_database:
  radius_scale: 0.975
  cant_offset_mm: -6.9
  chainage_offset_m: 18.0
positioning:
  odometry_scale_error: 0.0124
  gnss_noise_m: 4.45
