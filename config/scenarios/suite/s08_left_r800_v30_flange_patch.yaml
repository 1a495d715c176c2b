# Detection suite (rail-adhesion evaluate): cant deficiency 0.34 m/s²: a Low patch in the curve body drives the wheelset to the flange; Very Low in the run-out straight.
# cant deficiency in the curve body: +0.340 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1410 m.
name: s08_left_r800_v30_flange_patch
seed: 108
speed_mps: 30.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 400, radius_m: 800, cant_mm: 120, direction: left}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 860, end_m: 960, condition: low}
    - {start_m: 1260, end_m: 1320, condition: very_low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
