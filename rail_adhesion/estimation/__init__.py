"""estimation: the creep-force estimator (docs/estimator.md §7) and what it needs, without ROS.

Public names, by module:

- ``estimator``: :class:`CreepForceEstimator` — the filter around a stream of sensor messages
  (``process_stamp``, ``process_many``) and over a recorded run (``run_batch``);
  ``UnobservableSensorSetError``; it also re-exports the names below that callers use.
- ``settings``: ``EstimatorConfig``, ``load_estimator_config``, ``estimator_config_from_dict``.
- ``records``: ``TrackInputs``, ``CreepForceEstimate`` (built by ``make_estimate`` only),
  ``BatchEstimate``.
- ``kalman_kernel``: the fast filter, the compiled per-stamp step (numba: imported with the
  first filter, not with this package); ``filter``: the textbook reference on filterpy;
  ``stamp_kernel``, ``compiled_stamp``: the fast backend's whole stamp as one compiled call
  (auto-zero, z − D u, the step, the response bank, the estimate's numbers) and its Python
  side.
- ``batch``, ``track_inputs``, ``discrete``, ``model``, ``calibration``, ``response_bank``,
  ``faults``: a run at once, the track look-up, Φ/Γ/Q_d and CARE gains, the §7.2 model, the
  auto-zero, the response bank, the sensor fault guard.

The package imports none of them itself (a module's import costs only what it uses).
"""

__all__ = ["batch", "calibration", "compiled_stamp", "discrete", "estimator", "faults",
           "filter", "kalman_kernel", "model", "records", "response_bank", "settings",
           "stamp_kernel", "track_inputs"]
