# Recorded as bags/dry_curve: a right-hand curve (R = 800 m, cant 100 mm) at 30 m/s on dry rail,
# low irregularity. The 650 m straight lead-in lets the estimator auto-zero its sensor offsets
# (docs/estimator.md) before the curve.
name: dry_curve
seed: 21
speed_mps: 30.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 60}
    - {kind: curve, length_m: 300, radius_m: 800, cant_mm: 100, direction: right}
    - {kind: transition, length_m: 60}
    - {kind: straight, length_m: 80}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
sensors:
  rate_hz: 200
  noise_scale: 1.0
