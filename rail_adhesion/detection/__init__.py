"""detection: creep-force estimates → adhesion class per distance window → low-adhesion events.

Public names (in :mod:`rail_adhesion.detection.detector`): ``Detector`` (streaming),
``detect_batch`` (whole run, the same decisions), ``AdhesionState``, ``AdhesionEvent``,
``EVENT_OPEN`` / ``EVENT_UPDATE`` / ``EVENT_CLOSED``, ``DetectorConfig``,
``detector_config_from_dict``, ``load_detector_config``, ``predicted_slope_ratios``,
``creep_only_cant_deficiency_limit_mps2``. The parts: ``settings`` (parameters), ``bins``,
``evidence`` (slope fits, friction limit, response bank), ``classify`` (one window),
``events`` and ``localise`` (event opening, closing and extent).
"""
