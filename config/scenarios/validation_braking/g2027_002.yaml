# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 2
name: g2027_002
seed: 707079595
speed_profile:
- chainage_m: 0
  speed_mps: 38.3
- chainage_m: 972.9
  speed_mps: 38.3
- chainage_m: 1690.2
  speed_mps: 17.06
track:
  geo_origin:
    lat_deg: 51.59706
    lon_deg: -1.62725
    heading_deg: 92.5
  sections:
  - kind: straight
    length_m: 652.3
  - kind: transition
    length_m: 99.2
  - kind: curve
    length_m: 179.6
    radius_m: 1782.7
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 99.2
  - kind: straight
    length_m: 59.7
  - kind: transition
    length_m: 68.0
  - kind: curve
    length_m: 399.2
    radius_m: 2795.4
    cant_mm: 40.0
    direction: left
  - kind: transition
    length_m: 68.0
  - kind: straight
    length_m: 65.7
  - kind: transition
    length_m: 105.4
  - kind: curve
    length_m: 310.3
    radius_m: 1165.7
    cant_mm: 125.0
    direction: right
  - kind: transition
    length_m: 105.4
  - kind: straight
    length_m: 203.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1029.3
    end_m: 1215.1
    condition: very_low
  - start_m: 1457.6
    end_m: 1531.0
    condition: very_low
  - start_m: 2184.9
    end_m: 2225.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.43
truth:
  vehicle: vehicles/g2027_002.yaml
  creep_coefficient_scale: 1.062
track_database:
  radius_scale: 0.948
  cant_offset_mm: 10.6
  chainage_offset_m: -9.6
positioning:
  odometry_scale_error: 0.0129
  gnss_noise_m: 4.5
