# Built-in default scenario: the curving example of docs/physics.md §5.2 (R = 800 m, cant 120 mm,
# V = 30 m/s, a_nc = 0.34 m/s^2) with 80 m transitions, low-level German irregularity and a
# Low-adhesion patch in the curve body (chainage 380-780 m). At this cant deficiency Low has no
# creep-only equilibrium, so the patch drives the wheelset toward flange contact (§4.4, §5.2).
name: default_curve
seed: 7
speed_mps: 30.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 300}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 400, radius_m: 800, cant_mm: 120, direction: right}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 300}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 520, end_m: 600, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
