# Low-adhesion detector (rail_adhesion.detection.detector, docs/detection.md §8, §9.2): creep-force
# estimates -> adhesion class per distance window -> low-adhesion events.
# ROS 2 parameter-file layout (node "detector");
# rail_adhesion.detection.detector.load_detector_config() reads the same file. Every key is
# required; unknown keys and bad values are rejected with the key named
# (rail_adhesion.config.ConfigError). The paper's post-processing is not available (§8.1): every
# number here is our default, with the reason next to it.
#
# NO CLASS THRESHOLD APPEARS HERE. The classes are scored against the slope ratios that the
# configured Polach presets (contact.preset_family) predict at each window's observed creepages
# (§8.2); change the presets and every decision boundary moves with them. The numbers below are
# windowing, noise-model, gating and event-logic settings.

detector:
  ros__parameters:
    # -- windows (§8.5) -------------------------------------------------------------------------
    window_length_m: 20.0         # [m] distance window of one slope fit (§8.5: 20-50 m). 20 m puts
                                  #   3 windows (open_after_windows) wholly inside a 30 m patch at a
                                  #   5 m hop: the response-bank evidence of a window that is partly
                                  #   Dry is dominated by its Dry part (measured: a Dry 20 m stretch
                                  #   scores -400 to -9000, a Low one +200 to +450), so only wholly
                                  #   covered windows turn low; 20 m is still ~0.7 s at 30 m/s
                                  #   against the slowest wheelset mode (tau 0.1-0.35 s, §4.4)
    window_hop_m: 5.0             # [m] spacing of window ends (overlap = length - hop); a multiple
                                  #   of bin_length_m. Sets the event localisation granularity
                                  #   before the change-point refinement
    bin_length_m: 1.0             # [m] samples are averaged in bins of this length before fitting:
                                  #   a quasi-static low-pass that cuts estimate noise (and with it
                                  #   the errors-in-variables attenuation of the fit, §8.4) and
                                  #   decimates. 1 m = 33 ms at 30 m/s, above the estimator's ~7 ms
                                  #   correlation
    min_window_coverage: 0.8      # [-] fraction of a window's bins that must hold valid samples;
                                  #   otherwise the window is UNKNOWN (dropouts, standstill)
    min_bins_per_fit: 5           # [-] fewest bins a slope fit may use (>= 2)
    min_speed_mps: 1.0            # [m/s] windows slower than this are UNKNOWN (creepage = slip/V)

    # -- excitation and fit quality gates (§8.4: report UNKNOWN, never a guess) --------------------
    min_rms_creepage: 2.0e-5      # [-] RMS creepage a channel needs in a window to be fitted.
                                  #   Steady curving at a_nc = 0.34 m/s^2 gives ~2.3e-4 (§8.3); at
                                  #   balance the creepages are a few 1e-6 and the window is
                                  #   UNKNOWN. 2e-5 is ~10x the bin-mean creepage noise of the
                                  #   estimator
    min_fit_r2: 0.5               # [-] origin-fit R^2 = (sum F s)^2/(sum F^2 sum s^2) =
                                  #   forward/reverse regression slope; below it the
                                  #   errors-in-variables bracket of the slope is wider than a
                                  #   factor 2 and the channel is not used
    creepage_noise_correction: false # correct the errors-in-variables attenuation of the slope
                                  #   (§8.4) by the signal fraction 1 - n sigma_s^2 / sum s^2,
                                  #   sigma_s^2 from successive bin differences of s-hat; when true,
                                  #   min_fit_r2 should be 0 (a LOW window has a small force, hence
                                  #   a small R^2, by nature)
    min_signal_fraction: 0.5      # [-] fewest share of the creepage sum of squares that is
                                  #   excitation, not estimate noise; below it the channel is not
                                  #   used (UNKNOWN)
    fit_intercept: false          # false: F = -2 k s through the origin (§8.2), uses the steady
                                  #   curving level (the main excitation). true: F = c - 2 k s,
                                  #   robust to constant creepage/force biases but blind to steady
                                  #   curving
    longitudinal_min_curvature_per_m: 3.333e-4  # [1/m] (R <= 3000 m) the k_x fit is used only in
                                  #   curves: elsewhere the excitation of s_xL is
                                  #   irregularity-driven and its unmeasured -lambda y_t/r0 term
                                  #   biases k_x toward LOW (§8.4); the lateral fit carries straight
                                  #   track

    # -- noise model of the fitted slope ratios ----------------------------------------------------
    residual_correlation_length_m: 3.0   # [m] residual correlation length: effective number of
                                  #   independent bins = n * min(1, this/bin_length_m) in the slope
                                  #   standard error (dynamic response ~ V*tau = 3-10 m)
    estimate_correlation_length_m: 0.3   # [m] correlation length of the estimator's force error
                                  #   (~V/omega = 30/150 m): bin-mean force variance = P*min(1,
                                  #   this/bin) is a floor under the residual variance
    slope_ratio_model_std_lateral: 0.05  # [-] model-error std added to the lateral slope ratio: the
                                  #   estimator/contact-law mismatch (spin, K_gy, roll-rate term,
                                  #   c_jj) of a few %; also what keeps Dry/Wet honestly tied at
                                  #   small creepage
    slope_ratio_model_std_longitudinal: 0.15  # [-] same for the longitudinal ratio: s_xL is a small
                                  #   difference a kappa - lambda y/r0, so a 0.1 mm error in y-hat
                                  #   moves it by ~15 % in steady curving (§7.3 z6, §8.2)
    max_model_distance_sigma: 6.0 # [sigma] if no preset explains the fitted ratios within this RMS
                                  #   distance the window is UNKNOWN (estimate or model failure, not
                                  #   a condition)

    # -- classes -----------------------------------------------------------------------------------
    preset_family: null           # Polach preset family for the class models: null -> the vehicle's
                                  #   contact.preset_family; paper | polach2005 (the latter has only
                                  #   dry and wet; low and very_low then come from the paper's Table
                                  #   2)
    prior_probabilities: [0.25, 0.25, 0.25, 0.25]  # [-] prior P(DRY, WET, LOW, VERY_LOW),
                                                   #   normalised;
                                  #   uniform = decide on the data alone
    normal_min_dry_wet_share: 0.8 # [-] a Dry or Wet window is called so only when that class holds
                                  #   at least this share of P(DRY) + P(WET); else NORMAL (4): Dry
                                  #   or Wet, undecided (§8.3: their slopes are nearly equal at
                                  #   normal- running creepage). 0.8 from the reasoning that a coin
                                  #   flip is not a call (Dry/Wet right in 60-69 % of curve windows
                                  #   of the tuning suite); 0.5 = always Dry or Wet. Probabilities
                                  #   are kept as they are
    saturation_check: true        # multiply each class likelihood by P(|F_wheel| <= mu0 Q
                                  #   (1+margin)), per-wheel force from M_z/(2a) and F_y/2 (§8.3,
                                  #   §8.5): a force above a preset's friction limit excludes it,
                                  #   whatever the creepage
    saturation_margin: 0.1        # [-] allowance above mu0 Q (linear spin is not friction-bounded,
                                  #   §2.5)
    saturation_quantile: 0.9      # [-] the window's force statistic compared with each mu0 Q: this
                                  #   quantile of the 1 m bin wheel forces. A saturated contact
                                  #   under irregularity swings between 0 and mu0 Q, so its mean
                                  #   (0.5 would be ~the median) understates mu0; 0.9 keeps one
                                  #   noisy bin from deciding

    # -- dynamic-response evidence (rail_adhesion.estimation.response_bank, each estimate's) -----
    use_response_bank: true       # use the bank's log-likelihoods (false: slope fits and friction
                                  #   limit only, the detector without the bank)
    response_correlation_time_s: 0.1  # [s] the bank's per-sample log-likelihoods count every sample
                                      #   as
                                  #   independent; its model errors are correlated over about the
                                  #   wheelset modes' time constant (0.1-0.35 s, §4.4), so a window
                                  #   is weighted by sample interval / this (0.02 at 500 Hz).
                                  #   Measured on the 5-seed suite: weights 0.01-0.03 all meet the
                                  #   targets (Low vs Very Low 82.5-83.8 %), 0.1 lets the bank's
                                  #   Low/Very Low bias win (77.8 %), 0.2 75 %
    response_min_coverage: 0.8    # [-] share of a window's samples that must carry bank outputs
    response_split_low: true      # true: the bank also ranks Low against Very Low (their tangent
                                  #   slopes differ by 2x); false: it only separates {Dry, Wet} from
                                  #   {Low, Very Low} and the split is left to the slope fits and
                                  #   the saturation check
    response_max_nis_ratio: 6.0   # [-] the bank is used only if its best hypothesis has a window
                                  #   mean NIS <= this x 5 dof: in flange contact, or with a sensor
                                  #   fault, every linear creep model misfits and the bank says
                                  #   nothing. Measured: creep-only windows 2.7-3.3 at the
                                  #   configured sensor noise, ~4x that with twice the noise
                                  #   (noise_scale 2 runs); flange contact 50-460
    response_flange_nis_ratio: 10.0  # [-] above this x 5 dof the misfit itself flags the window as
                                  #   flange contact (§8.5 flange logic applies); >= the above

    # -- flange contact (§4.2, §4.4, §7.2, §8.5) --------------------------------------------------
    flange_window_fraction: 0.3   # [-] a window is in flange contact if the caller's flange_hint is
                                  #   true in at least this fraction of its bins
    flange_clearance_fraction: 0.9  # [-] ... or if the quasi-static displacement r0(a kappa -
                                    #   s_xL)/lambda
                                  #   reaches this fraction of the vehicle's flange clearance
    flange_evidence_factor: 1.0   # [-] likelihood factor, in a flange-contact window that is
                                  #   not hard flange contact (hard_flange_nis_ratio below), for
                                  #   classes that could curve creep-only at the window's |a_nc|
                                  #   (§4.4). 1 = no such evidence: with the vehicle apart from
                                  #   the model a Dry or Wet wheelset touches the flange in curves
                                  #   the nominal model takes creep-only (0.3 called 10 such
                                  #   stretches of tuning_mismatch Low, detection.md "Detection
                                  #   under mismatch: the flange windows")
    tangent_flange_evidence_factor: 0.3  # [-] likelihood factor for Dry and Wet in a flange-
                                  #   contact window on straight track (mean |kappa| below
                                  #   longitudinal_min_curvature_per_m): the creep forces of Dry
                                  #   and Wet centre the wheelset against irregularity; those of
                                  #   Low and Very Low, bounded by mu0 Q (physics.md §2.5), let it
                                  #   reach the flange. 1 = no such evidence. 0.3 as above (not 0:
                                  #   irregularity); tuning suite (5 seeds): patches found 80.0 ->
                                  #   95.3 %, false alarms unchanged; 0.1 gave the same; on the
                                  #   tuning mismatch set (tuning_mismatch/) 63 -> 68 % found,
                                  #   false alarms 15 -> 16 (detection.md "Detection under
                                  #   mismatch")

    # -- events (§8.5, §9.2) ----------------------------------------------------------------------
    open_after_windows: 3         # [-] consecutive LOW/VERY_LOW windows needed to open an event (N)
    close_after_windows: 3        # [-] consecutive not-low windows (incl. UNKNOWN) that close it
                                  #   (M, hysteresis); with the 5 m hop = 15 m of contrary evidence
    min_event_length_m: 20.0      # [m] an event opens only once its localised extent reaches this
    worst_condition_min_probability: 0.5  # [-] an event is VERY_LOW only if
                                  #   worst_condition_min_windows consecutive windows classified
                                  #   VERY_LOW with at least this probability (edge windows, which
                                  #   mix dry and very-low data, look LOW and do not downgrade it)
    worst_condition_min_windows: 3  # [windows] ... that many in a row (as open_after_windows: one
                                  #   window at the Low/Very Low boundary does not make the event
                                  #   Very Low). Measured on the 5-seed suite: "any one window"
                                  #   called 13 of 44 Low patches Very Low; the mean log-odds of all
                                  #   the event's windows called 19 of 37 Very Low patches Low (edge
                                  #   windows)
    very_low_max_utilised_adhesion: 0.012 # [-] an event is VERY_LOW when the median utilised
                                  #   adhesion F/Q (the saturation_quantile of the wheel force
                                  #   over the wheel load) of its windows without flange contact
                                  #   is at most this, else LOW; 0 = off (the rule above alone).
                                  #   The force level, not the slope: errors of the estimated
                                  #   creepages, which make the slope fits and the bank read
                                  #   Low as Very Low, do not move it. Tuning suite (5 seeds):
                                  #   patch medians <= 0.008 on Very Low, >= 0.0116 on Low; the
                                  #   Polach law at steady-curving creepage 0.011 / 0.022
                                  #   (detection.md §8.5 "Low or Very Low for an event")
    utilised_adhesion_min_windows: 1  # [windows] fewest such windows for the rule above; with
                                  #   fewer (an event wholly in flange contact) the flange rule
                                  #   below decides, with that off the consecutive-windows rule
    low_max_utilised_adhesion: 1.0  # [-] an event opens only while the median utilised adhesion
                                  #   of its windows without flange contact is at most this (a
                                  #   force no Low contact carries is Dry or Wet read as Low);
                                  #   1 = off
    # -- Low or Very Low in flange contact (detection.md §8.5 "Low or Very Low in flange contact")
    very_low_max_flange_moment_level: 0.0085  # [-] an event with no window outside flange
                                  #   contact is VERY_LOW when the median over its flange windows
                                  #   of the tread moment level (median |M_z|/(2a Q) of a window's
                                  #   bins: the tread's saturated creep moment between the
                                  #   flange's impacts, which scales with mu0) is at most this,
                                  #   else LOW; 0 = off (the consecutive-windows rule decides).
                                  #   Tuning suite (5 seeds), per flange-only patch: Low median
                                  #   0.0166, Very Low 0.0044; this is their geometric mean
                                  #   (detection.md §8.5 "Low or Very Low in flange contact")
    localise_change_point: true   # refine event start/end by a two-slope change point over the bins
                                  #   of the first/last low window; false -> the fallback point
    localise_fallback_fraction: 0.0 # [-] where in the first (last) low window an event starts
                                  #   (ends) when no significant change point is found: this
                                  #   share of the window from its start (from its end for the
                                  #   event's end); 0.5 = the midpoint. A window turns low only
                                  #   once the patch covers nearly all of it (window_length_m), so
                                  #   the change is near its leading edge. tuning_mismatch: median
                                  #   start error 10.1 / 8.4 / 7.4 m at 0.5 / 0.25 / 0; the tuning
                                  #   suite (5 seeds) 3.0 -> 2.0 m (detection.md "Detection apart
                                  #   from the model: the tread on the flange and the event edge")
    change_point_min_bins: 3      # [-] fewest bins on either side of a change point
    change_point_min_gain: 9.0    # [-] the change point must cut the normalised SSE by this (chi^2-
                                  #   like, ~3 sigma) over a single slope, else the midpoint is used

    # -- traction and braking (§8.6, detection/braking.py): the longitudinal creep curve and WSP ----
    braking_evidence: true        # use the longitudinal channel (runs with a speed profile) beside the
                                  #   lateral one; false -> lateral channel only
    braking_min_demand_n: 3000.0  # [N] |demand| at the rails from which a sample counts (0.26 m/s^2 at
                                  #   m_t = 11.4 t): below it the creepage (< 1.7e-4 on Dry) is within a
                                  #   few times the reference-speed bias left after calibration
    braking_min_speed_mps: 3.0    # [m/s] slower samples do not count: the creepage's error b/V from
                                  #   the reference speed grows as the train stops
    braking_min_fraction: 0.8     # [-] share of a window's longitudinal samples that must count (a
                                  #   window that only starts or ends a brake application says little)
    braking_force_std_n: 300.0    # [N] per wheel: noise of F = m_t a + R from the reference speed's
                                  #   two-state filter over a window (0.05 m/s^2 of acceleration)
    braking_force_model_std: 0.1  # [-] relative error of the predicted creep force: mass (load-weigh
                                  #   3 %), running resistance, contact law (Kalker coefficients)
    braking_creepage_std: 2.0e-5  # [-] creepage error of a window's mean from the tachometer noise
                                  #   (0.02 rad/s per sample, ~500 samples)
    braking_speed_error_mps: 0.004  # [m/s] reference-speed error left after the cruising calibration;
                                  #   the creepage error is this / V. Measured on the tuning suite
                                  #   s14-s19 (braking on Dry/Wet: mean (creepage - truth) x V of
                                  #   -0.0003 ... +0.0032 m/s per run), rounded up
    braking_wsp_factor: 1.0e-3    # [-] likelihood factor, in a window with WSP activity, of the
                                  #   presets that would have carried the demand without a slide
    braking_wsp_margin: 0.2       # [-] a preset "carries" the demand when its peak force exceeds the
                                  #   demand by this fraction (the WSP releases at 5 % creepage)
    braking_max_penalty: 30.0     # [-] a preset's braking log-likelihood is bounded this far below the
                                  #   best one: an unmodelled effect does not outvote every channel
    braking_slide_condition: true # an event with worst_condition_min_windows or more windows whose
                                  #   braking evidence had WSP activity takes Low / Very Low from those
                                  #   windows (the sliding force splits them, §8.6) by the sustained-
                                  #   windows rule, not from the utilised adhesion (a lateral force
                                  #   level); false -> the utilised adhesion decides as elsewhere.
                                  #   Tuning suite s14-s19 x 5 seeds, braked-through patches' condition
                                  #   13/35 -> see detection.md "The braking measures from evaluate"

    # -- detection under mismatch (detection.md "Detection under mismatch: the flange windows") --
    hard_flange_nis_ratio: 60.0   # [-] a flange-contact window whose response bank misfits
                                  #   with a best mean NIS above this x 5 dof is *hard* flange
                                  #   contact: the wheelset thrown onto the flange, as the nearly
                                  #   free wheelset of a Low contact is (>= response_flange_nis_
                                  #   ratio). Below it the flange is touched in steady curving.
                                  #   tuning_mismatch flange windows: best NIS > 300 in 78 % of
                                  #   those in Low/Very Low patches, 14 % on Dry/Wet; 40 and 100
                                  #   tried (found 37 / 34 of 38, start error 16.1 / 11.5 m)
    hard_flange_evidence_factor: 0.3  # [-] likelihood factor for Dry and Wet in a hard flange-
                                  #   contact window (instead of flange_evidence_factor and
                                  #   tangent_flange_evidence_factor); 1 = no such evidence.
                                  #   0.3 as tangent_flange_evidence_factor (not tuned)
    flange_friction_allowance: 0.05  # [-] x Q added to each preset's friction limit mu0 Q (1 +
                                  #   saturation_margin) in hard flange-contact windows: there only
                                  #   |M_z|/2a is taken as the tread force, but M_z also holds the
                                  #   flange's own friction moment (measured up to 0.1 Q inside
                                  #   Low and Very Low patches), which would otherwise exclude Low
                                  #   and Very Low where the tread runs at its mu0 Q. 0 = none.
                                  #   tuning_mismatch: 0.05 keeps Low to 0.116 Q (flange windows
                                  #   in its patches: median 0.067 Q; on Dry/Wet 0.158 Q); 1.0
                                  #   (no limit there) found 37/38 but 19 false alarms against 12
    flange_tread_min_share: 0.033 # [-] in a flange-contact window a preset whose mu0 Q times this
                                  #   exceeds the tread moment level (median |M_z|/(2a Q) of the
                                  #   window's bins, detection/flange_level.py) takes the factor
                                  #   below: at the flangeway clearance the treads run at large
                                  #   longitudinal creepage, their moment a share of mu0 Q whatever
                                  #   the railhead (detection.md §8.5). 0 = off. 0.033 puts Wet's
                                  #   bound at a level of 0.01 (Dry's 0.018): tuning_mismatch flange
                                  #   windows below 0.01: 6 of 1842 on Dry/Wet, 240 of 623 in Low
                                  #   and Very Low patches; the tuning suite 0 of 99, 299 of 802.
                                  #   0.025 / 0.04 / 0.05 tried (detection.md "Detection apart
                                  #   from the model: the tread on the flange and the event edge")
    flange_tread_evidence_factor: 0.3  # [-] that factor; 1 = no such evidence. 0.3 as
                                  #   hard_flange_evidence_factor (0.1 gave the same on
                                  #   tuning_mismatch)
    hard_flange_tread_limit: true # in a hard flange-contact window also check the median per-bin
                                  #   wheel force |(M_z/2a, F_y/2)| against each preset's mu0 Q (1 +
                                  #   saturation_margin): a wheelset thrown onto the flange touches
                                  #   it in a minority of the bins, between the impacts the force is
                                  #   the tread's alone (detection.md §8.5). tuning_mismatch: false
                                  #   alarms 12 -> 9, normal running 95.4 -> 96.8 %, patches found
                                  #   unchanged; the tuning suite (5 seeds) unchanged but Low vs
                                  #   Very Low 91.8 -> 92.9 % (detection.md "Detection apart from
                                  #   the model: the tread on the flange and the event edge")

    # -- the slope fits without the response bank (detection.md "False alarms without the
    #    response bank") ------------------------------------------------------------------------
    fit_pair_weight_without_bank: 0.05  # [-] weight of the slope fits' split between {Dry, Wet}
                                  #   and {Low, Very Low} in a window where the response bank
                                  #   gives no evidence; the split inside each pair keeps its full
                                  #   weight. 1 = as the fits say, 0 = the fits never decide
                                  #   between the pairs (as with the bank). The fits read the
                                  #   estimated force against the estimated creepage, biased toward
                                  #   LOW (§8.4); the bank is absent wherever its speed model
                                  #   restarts (braking, accelerating, a noisy odometry speed).
                                  #   Tuning suite s14-s19 x 5 seeds: false alarms with braking
                                  #   5 -> 1 (0 at 0, 1 at 0.1, 4 at 0.3); tuning_braking 5 -> 1;
                                  #   0 lost two patches of the 5-seed suite and one of
                                  #   tuning_mismatch, 0.05 and 0.1 none
    response_min_speed_mps: 15.0  # [m/s] windows slower than this take no evidence from the
                                  #   response bank (its misfit still flags flange contact);
                                  #   0 = the bank at every speed. tuning_braking: below 13 m/s
                                  #   the bank favoured Low or Very Low in 249 of 272 Dry/Wet
                                  #   windows, at 13-18 m/s in 2 of 124; s14-s19 x 5 seeds: false
                                  #   alarms 14 -> 8 (12 m/s: 14), tuning_braking 28 -> 13. The
                                  #   generated suites cruise at 15-55 m/s, so only the slow ends
                                  #   of speed profiles are affected

    # -- the vehicle's creep coefficient identified on line (detection.md "The creep coefficient
    #    identified on line") ----------------------------------------------------------------------
    creep_scale_identification: true # identify the vehicle's creep-coefficient scale: the running
                                  #   median of ln(r_y / r_y,Dry) over the qualifying windows
                                  #   before each window; the presets' slopes are predicted on a
                                  #   contact of that scale × the nominal creep coefficients
    creep_scale_min: 0.5          # [-] lower bound of the scale: measured Kalker coefficients of
                                  #   real contacts are 0.5-1.0 of the theory
    creep_scale_max: 1.2          # [-] upper bound (a preset's ±20 %)
    creep_scale_min_windows: 80   # [-] qualifying windows before the scale (and the bank
                                  #   offset) is used (400 m of 5 m hops); before, the nominal
                                  #   coefficients hold, so an early patch is not absorbed.
                                  #   tuning_mismatch: 40 the same
    creep_scale_max_windows: 2000 # [-] the baseline: the latest this many qualifying windows
                                  #   (10 km of hops)
    creep_scale_max_sigma: 0.05   # [-] the scale is used only while the standard error of its
                                  #   log median is at most this
    creep_scale_max_rms_creepage: 3.0e-4 # [-] a window qualifies only up to this RMS lateral
                                  #   creepage (the linear range: the slope is the creep
                                  #   coefficient's, not the friction's; §8.3 steady curving
                                  #   2-3e-4)
    bank_baseline_correction: true # take the response bank's persistent preference for {Low, Very
                                  #   Low} (the running median of its tempered pair log-odds over
                                  #   the same baseline, when above 0) off each window's odds: the
                                  #   bank's hypotheses are the nominal creep coefficients
    bank_baseline_max: 20.0       # [-] bound of that correction (tempered log-likelihood): a
                                  #   patch's windows give +1 to +12 (detection.md §8.5); a
                                  #   vehicle's own level reached +11 (tuning_mismatch_b g4242_039:
                                  #   conicity 0.10). tuning_mismatch_b: false alarms 27 -> 20 at
                                  #   20 (the same at 15 and 30); tuning_mismatch, tuning_braking
                                  #   and the suite the same as at 10 (detection.md "False alarms
                                  #   and the wheel's conicity")
    bank_baseline_spread: 1.5     # [-] what is taken off is the median + this × the odds' spread
                                  #   (1.4826 MAD over the baseline). tuning_mismatch: false
                                  #   alarms 8 -> 7 / 6 / 4 / 3 at 0 / 0.5 / 1 / 1.5 (2 and 3 the
                                  #   same as 1.5), patches found unchanged; the 5-seed suite
                                  #   unchanged (offset 0 on every run)
