# On-line identification of the primary suspension's stiffness (docs/estimator.md §7.12).
# Read by rail_adhesion.estimation.identification.load_identification_config(); every key
# required. Values from the reasoning given here, checked on config/scenarios/suite (the tuning
# set); nothing here was chosen on the validation set.
identification:
  enabled: true                 # run the identifier (reported in the summary and on
                                #   /estimator/identification)
  use_in_estimator: true        # the estimator changes to the identified stiffness once usable
  block_s: 0.5                  # [s] averaging block of z3 and z4: disjoint blocks make the
                                #   noise of successive block means independent; 0.5 s is
                                #   ≈ 14 m at 28 m/s, so a 150 m curve body gives ≥ 6 blocks
                                #   even at 55 m/s
  min_blocks: 20                # blocks fitted before the fit may be used (10 s of running)
  max_relative_std: 0.02        # 1σ of k_y/M_s, relative, below which the estimator uses the
                                #   identified stiffness: 2 % of k_y is ≈ 0.2 kN of F_y at
                                #   a_nc = 1 m/s², a tenth of the error a 20 % stiffness error
                                #   causes
  straight_curvature_per_m: 1.0  # [1/m] the model changes only where the track input is
                                #   straighter than this (R > 20 km): there the deflection is
                                #   ≈ 0 and the change puts no step into the forces
  min_speed_mps: 2.0            # [m/s] samples slower than this are not used
  yaw_follows_lateral: true     # k_ψ takes the lateral scale (k_ψ is not identifiable apart from
                                #   the creep moment, §7.3 mode (i)); false: k_ψ stays nominal
