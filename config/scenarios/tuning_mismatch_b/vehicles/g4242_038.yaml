constants:
  gravity_mps2: 9.81
contact:
  limit_to_friction: true
  poisson: 0.25
  preset_family: paper
  semi_axis_x_m: 0.006581345573263636
  semi_axis_y_m: 0.00438756371550909
  shear_modulus_pa: 80000000000.0
  spin_method: linear
flange:
  angle_rad: 1.1345
  clearance_m: 0.007
  friction_coefficient: 0.3
  radius_offset_m: 0.02
  stiffness_npm: 50000000.0
longitudinal:
  davis_a_n: 150.0
  davis_b_nspm: 5.0
  davis_c_ns2pm2: 0.5
  max_brake_force_n: 17000.0
  max_traction_force_n: 12000.0
  min_speed_mps: 0.5
  speed_gain_nspm: 10000.0
  spin_inertia_kgm2: 120.0
  stop_speed_mps: 0.1
  wsp_cut_fraction: 0.0
  wsp_min_release_s: 0.2
  wsp_readhesion_creepage: 0.02
  wsp_reapply_s: 0.5
  wsp_release_creepage: 0.05
normal_load:
  cg_height_m: 1.5
  load_transfer: false
profile:
  conicity: 0.1541
  contact_angle_rad: null
  kind: conical
suspended_mass:
  mass_kg: null
suspension:
  lateral_damping_nspm: 9414.975185857087
  lateral_stiffness_npm: 7991438.559634314
  longitudinal_damping_nspm: 9414.975185857087
  longitudinal_stiffness_npm: 7725057.27431317
  spring_semi_spacing_m: 1.0
track:
  rail_spacing_m: 1.5
wheelset:
  axle_load_n: 113511.32479393505
  half_contact_spacing_m: 0.7465
  mass_kg: 1650.0
  rolling_radius_m: 0.4575
  yaw_inertia_kgm2: 1200.0
