# Detection suite (rail-adhesion evaluate): Wet background, large radius: Very Low in the entry transition, Low in the curve body.
# cant deficiency in the curve body: +0.293 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1460 m.
name: s10_left_r1500_v35_wet_patches
seed: 110
speed_mps: 35.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 450, radius_m: 1500, cant_mm: 80, direction: left}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: low}
adhesion:
  default: wet
  patches:
    - {start_m: 690, end_m: 720, condition: very_low}
    - {start_m: 850, end_m: 970, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
