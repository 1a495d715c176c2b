# Detection suite (rail-adhesion evaluate): service braking in a curve on Wet, Very Low patch (docs/physics.md §4.6).
# 650 m straight lead-in at 32 m/s (auto-zero); in the curve body 0.8 m/s^2 from 32 to 15 m/s
# (chainage 800-1300 m), then 15 m/s to the end. Wet (mu0 0.30) carries the 9 kN demand; the
# Very Low patch (mu0 0.03) does not: slide and WSP there.
name: s15_right_r1000_brake_wet
seed: 115
speed_profile:
  - {chainage_m: 0, speed_mps: 32}
  - {chainage_m: 800, speed_mps: 32}
  - {chainage_m: 1300, speed_mps: 15}
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 90}
    - {kind: curve, length_m: 600, radius_m: 1000, cant_mm: 110, direction: right}
    - {kind: transition, length_m: 90}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: low}
adhesion:
  default: wet
  patches:
    - {start_m: 1000, end_m: 1060, condition: very_low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
