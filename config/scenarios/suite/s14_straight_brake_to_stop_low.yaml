# Detection suite (rail-adhesion evaluate): service braking through low adhesion (docs/physics.md §4.6).
# 650 m straight lead-in at 30 m/s (auto-zero), then 1.0 m/s^2 to a stop at 1100 m (v^2 linear over
# 450 m), 15 s dwell, departure at 0.8 m/s^2 to 20 m/s. A Low patch where the train brakes at
# 25-20 m/s: the demand (11.4 kN) exceeds the adhesion (~6.8 kN), so the wheel slides and WSP cycles.
name: s14_straight_brake_to_stop_low
seed: 114
speed_profile:
  - {chainage_m: 0, speed_mps: 30}
  - {chainage_m: 650, speed_mps: 30}
  - {chainage_m: 1100, speed_mps: 0, dwell_s: 15}
  - {chainage_m: 1350, speed_mps: 20}
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 1450}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 800, end_m: 880, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
