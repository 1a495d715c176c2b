# Vehicle parameters: one wheelset, linear primary suspension, suspended mass fixed in yaw.
# SI units throughout. The paper's own parameters are NOT published (docs/physics.md §6.1), so these
# are the defaults of docs/physics.md §6.3, built on the nearest public set of §6.2 ("a public code
# source": a MATLAB parameter file for a high-speed bogie vehicle, origin not stated) plus
# placeholders marked as such. Every key is required; null is allowed only where stated.

wheelset:
  mass_kg: 1650.0                 # m_w [kg]; §6.2 public set
  yaw_inertia_kgm2: 1200.0        # I_w [kg m^2]; §6.2 public set
  axle_load_n: 1.117e5            # W [N], load per wheelset incl. its own weight; §6.2 public set
  rolling_radius_m: 0.4575        # r0 [m]; §6.2 public set
  half_contact_spacing_m: 0.7465  # a [m], half lateral distance between contact points; §6.2 ("b"
                                  # there)

suspended_mass:
  mass_kg: null                   # M_s [kg]; null -> W/g - m_w = 9736 kg (§6.3, [computed],
                                  # assuming W includes the wheelset weight)

suspension:
  lateral_stiffness_npm: 7.5e6       # k_y [N/m] per wheelset; §6.2 "double" k_py, our
                                     # interpretation (§6.3)
  lateral_damping_nspm: 1.0e4        # c_y [N s/m]; placeholder (§6.3), tune
  longitudinal_stiffness_npm: 7.25e6 # k_x [N/m] per side; half of the §6.2 "double" k_px (§6.3)
  longitudinal_damping_nspm: 1.0e4   # c_x [N s/m] per side; placeholder (§6.3), tune
  spring_semi_spacing_m: 1.0         # b_1 [m], lateral semi-spacing of the springs; placeholder
                                     # (§6.3) -> k_psi = 2 k_x b_1^2 = 1.45e7 N m/rad (§4.1, §6.3)

profile:
  kind: conical                   # conical | table (§2.7)
  conicity: 0.15                  # lambda [-]; typical value (§6.2: 0.15-0.2; the §6.2 public file
                                  # has 0.05, which puts the §5.2 example beyond flange clearance,
                                  # §6.3). For kind: table, null -> the table's equivalent conicity
                                  # at 3 mm.
  contact_angle_rad: null         # delta0 [rad], tread contact angle; null -> = conicity (cone,
                                  # §6.3). Real treads: 0.02-0.05 (§2.7); for kind: table, null ->
                                  # table value at y = 0
  # table: profiles/synthetic_cone_arc.csv   # kind: table only; path relative to this file

contact:
  semi_axis_x_m: 0.006            # a_e [m], rolling direction; a public code source, "not from
                                  # measured profiles" (§2.6)
  semi_axis_y_m: 0.004            # b_e [m], lateral; same source (§2.6)
  shear_modulus_pa: 8.0e10        # G [Pa]; public code sources (8.1e10 and 8.4e10 also used) (§6.3)
  poisson: 0.25                   # nu [-]; public code sources (0.3 in one) (§6.3)
  preset_family: paper            # Polach parameter family: paper (Table 2, §2.2) | polach2005
  spin_method: linear             # none | linear (the paper's "linear, Kalker approach") |
                                  # polach1999 (§2.5)
  limit_to_friction: true         # optional (true): each wheel's combined tangential force, spin
                                  # included, is scaled back to |F| <= mu Q (§2.5)

flange:
  clearance_m: 0.007              # y_fl [m], tread-to-flange clearance of the minimum flange model
                                  # (§4.2)
  stiffness_npm: 5.0e7            # k_fl [N/m], one-sided flange spring (§4.2); our default
  angle_rad: 1.1345               # optional (65 deg): flange angle gamma to the horizontal, 60-70
                                  # deg in service profiles (§4.5)
  friction_coefficient: 0.3       # optional (0.3): mu_f at the flange / gauge face, dry
                                  # unlubricated; 0 = the frictionless spring (§4.5)
  radius_offset_m: 0.02           # optional (0.02): flange contact radius minus r0 [m], 15-25 mm
                                  # (§4.5)

normal_load:
  load_transfer: false            # false: N_L = N_R = W/2 (default, consistent with K_gy = W
                                  # lambda/a, §4.3)
  cg_height_m: 1.5                # h_s [m], suspended-mass centre of gravity above rail;
                                  # placeholder, used only with load_transfer (§4.2)

track:
  rail_spacing_m: 1.50            # 2b_r [m], rail-centre spacing for 1435 mm gauge (§5.2)

constants:
  gravity_mps2: 9.81              # g [m/s^2]; standard value (§6.3)

longitudinal:                     # optional section, every key optional (defaults below); §4.6
  spin_inertia_kgm2: 120.0        # I_yy [kg m^2], wheelset with brake discs about its axle;
                                  # placeholder
  davis_a_n: 150.0                # Davis A [N] per wheelset (~1.3 N/kN rolling resistance);
                                  # placeholder
  davis_b_nspm: 5.0               # Davis B [N s/m] per wheelset; placeholder
  davis_c_ns2pm2: 0.5             # Davis C [N s^2/m^2] per wheelset (a 16th of a 4-car unit's
                                  # drag); placeholder
  max_traction_force_n: 12000.0   # traction force limit at the rail [N] (~1.0 m/s^2 for m_t = 11.4
                                  # t)
  max_brake_force_n: 17000.0      # brake force limit at the rail [N] (~1.5 m/s^2, emergency rate)
  speed_gain_nspm: 10000.0        # speed-error gain of the profile-following controller [N s/m]
  wsp_release_creepage: 0.05      # WSP releases the brake (anti-slip the drive) when |xi| exceeds
                                  # this
  wsp_readhesion_creepage: 0.02   # ... and re-applies once |xi| is below this (< release)
  wsp_min_release_s: 0.2          # shortest release [s]
  wsp_reapply_s: 0.5              # ramp from the cut level back to the full demand [s]
  wsp_cut_fraction: 0.0           # share of the demand kept during a release [0, 1)
  min_speed_mps: 0.5              # creepage denominators use max(V, this) near standstill [m/s]
  stop_speed_mps: 0.1             # the train stands when slower than this at a demanded stop [m/s]
