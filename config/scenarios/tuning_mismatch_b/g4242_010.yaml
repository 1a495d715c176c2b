# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 10
name: g4242_010
seed: 867750663
speed_mps: 21.63
track:
  geo_origin:
    lat_deg: 52.84516
    lon_deg: -2.67261
    heading_deg: 304.2
  sections:
  - kind: straight
    length_m: 721.7
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 333.5
    radius_m: 2030.3
    cant_mm: 15.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 192.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 659.2
    end_m: 686.6
    condition: low
  - start_m: 905.0
    end_m: 1097.9
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.78
truth:
  vehicle: vehicles/g4242_010.yaml
  creep_coefficient_scale: 1.029
track_database:
  radius_scale: 1.036
  cant_offset_mm: 1.9
  chainage_offset_m: 14.3
positioning:
  odometry_scale_error: 0.0086
  gnss_noise_m: 2.24
