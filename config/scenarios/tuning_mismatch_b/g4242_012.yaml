# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 12
name: g4242_012
seed: 408772336
speed_mps: 26.16
track:
  geo_origin:
    lat_deg: 51.23754
    lon_deg: -2.8122
    heading_deg: 167.4
  sections:
  - kind: straight
    length_m: 681.7
  - kind: transition
    length_m: 46.6
  - kind: curve
    length_m: 266.7
    radius_m: 727.2
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 46.6
  - kind: straight
    length_m: 161.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 651.7
    end_m: 715.2
    condition: very_low
  - start_m: 826.3
    end_m: 966.3
    condition: low
  - start_m: 1049.7
    end_m: 1134.6
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.61
truth:
  vehicle: vehicles/g4242_012.yaml
  creep_coefficient_scale: 0.931
track_database:
  radius_scale: 1.079
  cant_offset_mm: 3.1
  chainage_offset_m: 11.1
positioning:
  odometry_scale_error: -0.0085
  gnss_noise_m: 3.06
