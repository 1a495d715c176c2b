constants:
  gravity_mps2: 9.81
contact:
  limit_to_friction: true
  poisson: 0.25
  preset_family: paper
  semi_axis_x_m: 0.006211281955914973
  semi_axis_y_m: 0.004140854637276648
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
  conicity: 0.1471
  contact_angle_rad: null
  kind: conical
suspended_mass:
  mass_kg: null
suspension:
  lateral_damping_nspm: 10287.516448341865
  lateral_stiffness_npm: 8602057.146439219
  longitudinal_damping_nspm: 10287.516448341865
  longitudinal_stiffness_npm: 8315321.908224579
  spring_semi_spacing_m: 1.0
track:
  rail_spacing_m: 1.5
wheelset:
  axle_load_n: 106390.21346859957
  half_contact_spacing_m: 0.7465
  mass_kg: 1650.0
  rolling_radius_m: 0.4575
  yaw_inertia_kgm2: 1200.0
