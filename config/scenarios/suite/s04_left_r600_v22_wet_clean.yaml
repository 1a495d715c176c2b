# Detection suite (rail-adhesion evaluate): left-hand R 600 below balance (cant excess), all Wet.
# cant deficiency in the curve body: +0.153 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1360 m.
name: s04_left_r600_v22_wet_clean
seed: 104
speed_mps: 22.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 350, radius_m: 600, cant_mm: 100, direction: left}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: low}
adhesion:
  default: wet
sensors:
  rate_hz: 500
  noise_scale: 1.0
