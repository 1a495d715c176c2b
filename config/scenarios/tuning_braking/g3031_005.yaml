# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 5
name: g3031_005
seed: 488507404
speed_profile:
- chainage_m: 0
  speed_mps: 17.35
- chainage_m: 1289.2
  speed_mps: 17.35
- chainage_m: 1400.5
  speed_mps: 8.0
track:
  geo_origin:
    lat_deg: 52.06895
    lon_deg: -2.78674
    heading_deg: 291.1
  sections:
  - kind: straight
    length_m: 730.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 322.0
    radius_m: 487.4
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 63.4
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 227.6
    radius_m: 4430.7
    cant_mm: 10.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 74.8
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 224.7
    radius_m: 807.7
    cant_mm: 55.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 245.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1334.2
    end_m: 1495.5
    condition: low
  - start_m: 1874.3
    end_m: 2011.9
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.7
truth:
  vehicle: vehicles/g3031_005.yaml
  creep_coefficient_scale: 1.146
track_database:
  radius_scale: 0.943
  cant_offset_mm: -11.4
  chainage_offset_m: 8.1
positioning:
  odometry_scale_error: -0.0054
  gnss_noise_m: 3.58
