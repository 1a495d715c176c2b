# When an estimate may be judged (docs/estimator.md §7.13): the filter's settling after its start
# or a divergence reset, and the straight-track auto-zero. Read by
# rail_adhesion.estimation.start_up.load_start_up_config(); every key required. Values from the
# reasoning given here, checked on config/scenarios/suite (the tuning set) and the cold-start
# runs of docs/estimator.md §7.13; nothing here was chosen on the validation set.
start_up:
  settle_m: 50.0                # [m] the estimates of the first metres after a start (or a
                                #   stream restart; not after a divergence reset, which re-converges
                                #   in ≈ 0.1 s) are held back from the detector: the forces converge in
                                #   < 0.2 s (11 m at 55 m/s), and the first 20 m windows that hold
                                #   the transient must not be judged (measured in §7.13)
  require_calibration: false    # true: also hold everything until the auto-zero is calibrated
                                #   (≈ 550 m of straight); a route without that much straight is
                                #   then never judged. false: judged uncalibrated, with the
                                #   offsets' error (§7.13 gives both)
