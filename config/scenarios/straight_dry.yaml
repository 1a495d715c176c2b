# Straight dry track with high-level irregularity: the irregularity is the only excitation
# (docs/physics.md §5.3, docs/detection.md §8.4). No geo origin, so latitude/longitude are NaN.
name: straight_dry
seed: 3
speed_mps: 40.0
track:
  sections:
    - {kind: straight, length_m: 1200}
  irregularity: {kind: psd, level: high}
adhesion:
  default: dry
sensors:
  rate_hz: 500
  noise_scale: 1.0
