# Left-hand curve (kappa < 0, right rail high) on wet rail with a Very Low patch in the curve
# body. R = 1200 m, cant 100 mm at 30 m/s: a_nc = V^2 kappa - g theta_c = -0.750 + 0.654
# = -0.096 m/s^2 (outward = -y for a left-hand curve), closer to balance than the default.
name: left_curve_wet
seed: 11
speed_mps: 30.0
vehicle: config/vehicle.yaml
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 0.0}
  sections:
    - {kind: straight, length_m: 250}
    - {kind: transition, length_m: 100}
    - {kind: curve, length_m: 500, radius_m: 1200, cant_mm: 100, direction: left}
    - {kind: transition, length_m: 100}
    - {kind: straight, length_m: 250}
  irregularity: {kind: psd, level: low}
adhesion:
  default: wet
  patches:
    - {start_m: 500, end_m: 620, condition: very_low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
