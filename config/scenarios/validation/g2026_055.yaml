# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 55
name: g2026_055
seed: 813060639
speed_mps: 23.59
track:
  geo_origin:
    lat_deg: 53.60773
    lon_deg: -2.49767
    heading_deg: 347.2
  sections:
  - kind: straight
    length_m: 689.4
  - kind: transition
    length_m: 41.0
  - kind: curve
    length_m: 156.1
    radius_m: 382.6
    cant_mm: 90.0
    direction: left
  - kind: transition
    length_m: 41.0
  - kind: straight
    length_m: 242.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 622.0
    end_m: 674.3
    condition: low
  - start_m: 922.5
    end_m: 1088.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.23
truth:
  vehicle: vehicles/g2026_055.yaml
  creep_coefficient_scale: 0.861
track_database:
  radius_scale: 0.925
  cant_offset_mm: 3.5
  chainage_offset_m: 3.2
positioning:
  odometry_scale_error: 0.0125
  gnss_noise_m: 2.29
