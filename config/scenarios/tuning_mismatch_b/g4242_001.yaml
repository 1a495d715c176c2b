# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 1
name: g4242_001
seed: 1545808107
speed_mps: 17.94
track:
  geo_origin:
    lat_deg: 50.55271
    lon_deg: 0.21652
    heading_deg: 203.8
  sections:
  - kind: straight
    length_m: 760.8
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 174.0
    radius_m: 1998.1
    cant_mm: 15.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 202.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 623.3
    end_m: 693.2
    condition: low
  - start_m: 770.9
    end_m: 802.8
    condition: very_low
  - start_m: 1005.0
    end_m: 1145.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.58
truth:
  vehicle: vehicles/g4242_001.yaml
  creep_coefficient_scale: 0.903
track_database:
  radius_scale: 1.073
  cant_offset_mm: 10.3
  chainage_offset_m: -19.0
positioning:
  odometry_scale_error: 0.01
  gnss_noise_m: 3.1
