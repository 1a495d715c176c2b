# Parameters of the network map of low adhesion (rail-adhesion map; docs/network.md).
network:
  merge_sigmas: 3.0             # [-] two runs' events of one site lie within this many standard
                                #   deviations of their combined chainage error: the default merge
                                #   distance is merge_sigmas * sqrt(2) * the largest chainage sigma
                                #   the route's runs report (docs/network.md §2)
  min_merge_m: 5.0              # [m] the default merge distance is at least this (the detector's
                                #   localisation step): events closer than this are one site
  confidence_half_life_days: 30.0  # [d] a detection (or a pass without one) counts half as much
                                #   after this long (docs/network.md §3)
  track_spacing_m: 5.0          # [m] a run's track is kept as a point every this much chainage
