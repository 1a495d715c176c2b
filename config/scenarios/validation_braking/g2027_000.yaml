# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 0
name: g2027_000
seed: 1085373862
speed_profile:
- chainage_m: 0
  speed_mps: 15.32
- chainage_m: 732.4
  speed_mps: 15.32
- chainage_m: 840.7
  speed_mps: 8.0
track:
  geo_origin:
    lat_deg: 50.53909
    lon_deg: -3.9553
    heading_deg: 137.6
  sections:
  - kind: straight
    length_m: 707.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 224.4
    radius_m: 1060.3
    cant_mm: 30.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 243.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 661.9
    end_m: 689.3
    condition: low
  - start_m: 781.4
    end_m: 819.3
    condition: very_low
  - start_m: 948.3
    end_m: 1102.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.83
truth:
  vehicle: vehicles/g2027_000.yaml
  creep_coefficient_scale: 1.095
track_database:
  radius_scale: 0.975
  cant_offset_mm: 4.4
  chainage_offset_m: 23.7
positioning:
  odometry_scale_error: 0.0085
  gnss_noise_m: 4.08
