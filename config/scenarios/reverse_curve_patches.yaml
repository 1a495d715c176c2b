# Reverse (S) curve: right-hand R = 1000 m, a curve-to-curve transition ramping kappa from
# +1/1000 to -1/1500 (and the cant from +100 to -80 mm), then a left-hand R = 1500 m.
# Wet and Low patches, near-balanced speed 25 m/s (a_nc = 0.63 - 0.65 = -0.03 m/s^2 in the first curve).
name: reverse_curve_patches
seed: 5
speed_mps: 25.0
track:
  geo_origin: {lat_deg: 51.5000, lon_deg: -0.1200, heading_deg: 45.0}
  sections:
    - {kind: straight, length_m: 200}
    - {kind: transition, length_m: 60}
    - {kind: curve, length_m: 300, radius_m: 1000, cant_mm: 100, direction: right}
    - {kind: transition, length_m: 120}
    - {kind: curve, length_m: 300, radius_m: 1500, cant_mm: 80, direction: left}
    - {kind: transition, length_m: 60}
    - {kind: straight, length_m: 200}
  irregularity: {kind: none}
adhesion:
  default: dry
  patches:
    - {start_m: 300, end_m: 420, condition: wet}
    - {start_m: 760, end_m: 880, condition: low}
sensors:
  rate_hz: 250
  noise_scale: 0.5
