# Detection suite (rail-adhesion evaluate): the §5.2 curving example, all Dry: false alarms in transitions and curve.
# cant deficiency in the curve body: +0.340 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1410 m.
name: s03_right_r800_v30_dry_clean
seed: 103
speed_mps: 30.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 400, radius_m: 800, cant_mm: 120, direction: right}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
sensors:
  rate_hz: 500
  noise_scale: 1.0
