constants:
  gravity_mps2: 9.81
contact:
  limit_to_friction: true
  poisson: 0.25
  preset_family: paper
  semi_axis_x_m: 0.005192733032451392
  semi_axis_y_m: 0.0034618220216342615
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
  conicity: 0.2399
  contact_angle_rad: null
  kind: conical
suspended_mass:
  mass_kg: null
suspension:
  lateral_damping_nspm: 8750.905134678556
  lateral_stiffness_npm: 6453731.788036975
  longitudinal_damping_nspm: 8750.905134678556
  longitudinal_stiffness_npm: 6238607.39510241
  spring_semi_spacing_m: 1.0
track:
  rail_spacing_m: 1.5
wheelset:
  axle_load_n: 121329.1749064756
  half_contact_spacing_m: 0.7465
  mass_kg: 1650.0
  rolling_radius_m: 0.4575
  yaw_inertia_kgm2: 1200.0
