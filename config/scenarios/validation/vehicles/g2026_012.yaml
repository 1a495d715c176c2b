constants:
  gravity_mps2: 9.81
contact:
  limit_to_friction: true
  poisson: 0.25
  preset_family: paper
  semi_axis_x_m: 0.0054629106324840995
  semi_axis_y_m: 0.003641940421656066
  shear_modulus_pa: 80000000000.0
  spin_method: linear
flange:
  angle_rad: 1.1345
  clearance_m: 0.007
  friction_coefficient: 0.3
  radius_offset_m: 0.02
  stiffness_npm: 50000000.0
normal_load:
  cg_height_m: 1.5
  load_transfer: false
profile:
  conicity: 0.1101
  contact_angle_rad: null
  kind: conical
suspended_mass:
  mass_kg: null
suspension:
  lateral_damping_nspm: 10663.473874825344
  lateral_stiffness_npm: 9352036.62764812
  longitudinal_damping_nspm: 10663.473874825344
  longitudinal_stiffness_npm: 9040302.073393183
  spring_semi_spacing_m: 1.0
track:
  rail_spacing_m: 1.5
wheelset:
  axle_load_n: 136501.0660218837
  half_contact_spacing_m: 0.7465
  mass_kg: 1650.0
  rolling_radius_m: 0.4575
  yaw_inertia_kgm2: 1200.0
