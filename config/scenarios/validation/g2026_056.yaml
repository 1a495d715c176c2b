# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 56
name: g2026_056
seed: 983675151
speed_mps: 22.55
track:
  geo_origin:
    lat_deg: 52.27747
    lon_deg: 0.1907
    heading_deg: 198.8
  sections:
  - kind: straight
    length_m: 721.2
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 304.0
    radius_m: 4170.4
    cant_mm: 10.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 63.9
  - kind: transition
    length_m: 57.3
  - kind: curve
    length_m: 304.2
    radius_m: 1997.5
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 57.3
  - kind: straight
    length_m: 203.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 700.3
    end_m: 760.8
    condition: low
  - start_m: 1477.8
    end_m: 1551.1
    condition: very_low
  - start_m: 1691.8
    end_m: 1739.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.57
truth:
  vehicle: vehicles/g2026_056.yaml
  creep_coefficient_scale: 0.934
track_database:
  radius_scale: 0.957
  cant_offset_mm: 11.7
  chainage_offset_m: -14.2
positioning:
  odometry_scale_error: -0.0146
  gnss_noise_m: 3.33
