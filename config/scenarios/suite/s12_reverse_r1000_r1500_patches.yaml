# Detection suite (rail-adhesion evaluate): reverse curve near balance in both curves.
# cant deficiency in the curve bodies: -0.029, -0.107 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1640 m.
name: s12_reverse_r1000_r1500_patches
seed: 112
speed_mps: 25.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 60}
    - {kind: curve, length_m: 300, radius_m: 1000, cant_mm: 100, direction: right}
    - {kind: transition, length_m: 120}
    - {kind: curve, length_m: 300, radius_m: 1500, cant_mm: 80, direction: left}
    - {kind: transition, length_m: 60}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 800, end_m: 870, condition: low}
    - {start_m: 1200, end_m: 1240, condition: very_low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
