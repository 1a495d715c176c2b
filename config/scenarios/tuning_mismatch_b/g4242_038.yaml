# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 38
name: g4242_038
seed: 1615491222
speed_mps: 24.08
track:
  geo_origin:
    lat_deg: 54.84453
    lon_deg: -2.63054
    heading_deg: 254.6
  sections:
  - kind: straight
    length_m: 736.4
  - kind: transition
    length_m: 53.4
  - kind: curve
    length_m: 184.0
    radius_m: 2322.0
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 53.4
  - kind: straight
    length_m: 213.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 737.5
    end_m: 819.9
    condition: very_low
  - start_m: 951.3
    end_m: 994.6
    condition: very_low
  - start_m: 1058.4
    end_m: 1124.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.38
truth:
  vehicle: vehicles/g4242_038.yaml
  creep_coefficient_scale: 0.868
track_database:
  radius_scale: 0.925
  cant_offset_mm: 11.2
  chainage_offset_m: -11.3
positioning:
  odometry_scale_error: 0.0066
  gnss_noise_m: 3.36
