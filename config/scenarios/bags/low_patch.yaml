# Recorded as bags/low_patch: a left-hand curve (R = 800 m, cant 100 mm) near its balancing
# speed (22.9 m/s) with a 60 m Low-adhesion patch ("leaves on the line") in the curve body and a
# 40 m Very Low patch on the exit straight. Near balance Low stays in creep-only curving
# (docs/physics.md §4.4), so the patch shows in the creep forces rather than as flange contact.
name: low_patch
seed: 22
speed_mps: 23.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 60}
    - {kind: curve, length_m: 300, radius_m: 800, cant_mm: 100, direction: left}
    - {kind: transition, length_m: 60}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 820, end_m: 880, condition: low}
    - {start_m: 1110, end_m: 1150, condition: very_low}
sensors:
  rate_hz: 200
  noise_scale: 1.0
