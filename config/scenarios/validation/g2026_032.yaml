# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 32
name: g2026_032
seed: 735273162
speed_mps: 51.02
track:
  geo_origin:
    lat_deg: 51.25416
    lon_deg: -1.74342
    heading_deg: 59.7
  sections:
  - kind: straight
    length_m: 783.7
  - kind: transition
    length_m: 141.3
  - kind: curve
    length_m: 170.5
    radius_m: 2302.1
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 141.3
  - kind: straight
    length_m: 63.2
  - kind: transition
    length_m: 136.3
  - kind: curve
    length_m: 391.6
    radius_m: 3758.5
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 136.3
  - kind: straight
    length_m: 284.2
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1192.4
    end_m: 1298.6
    condition: very_low
  - start_m: 1544.2
    end_m: 1718.9
    condition: very_low
  - start_m: 2010.3
    end_m: 2195.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.66
truth:
  vehicle: vehicles/g2026_032.yaml
  creep_coefficient_scale: 0.922
track_database:
  radius_scale: 0.927
  cant_offset_mm: -4.7
  chainage_offset_m: -14.1
positioning:
  odometry_scale_error: -0.0126
  gnss_noise_m: 3.69
