# Braking example (docs/physics.md §4.6, §5.4): the default curve's track, a station stop in
# the far straight and a Low patch where the train brakes for it at 1.0 m/s^2 (30 -> 0 m/s over
# 450 m, starting at chainage 780 m). On Low the demand exceeds the adhesion: the wheel slides,
# WSP cycles and the train stops beyond the stop point; after a 10 s dwell it leaves at 0.8 m/s^2.
name: braking_station_stop
seed: 7
speed_profile:
  - {chainage_m: 0, speed_mps: 30}
  - {chainage_m: 780, speed_mps: 30}
  - {chainage_m: 1230, speed_mps: 0, dwell_s: 10}
  - {chainage_m: 1480, speed_mps: 20}
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 300}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 400, radius_m: 800, cant_mm: 120, direction: right}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 700}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 950, end_m: 1050, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
