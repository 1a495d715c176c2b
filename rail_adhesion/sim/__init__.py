"""sim: the truth simulator (docs/physics.md §4, docs/estimator.md §7.3) — the one source of ground
truth, imported by
neither estimation nor detection.

- ``dynamics``: ``Simulator``, ``WheelsetDynamics``, ``TruthRecord``, ``TruthSample``,
  ``steady_curving``, ``critical_speed_mps``, ``simulate_reference``.
- ``rk4_kernel``: ``integrate_chunk``, ``contact_detail`` (the compiled RK4 loop).
- ``longitudinal``: ``VaryingSpeedSimulator`` (speed profile, traction, braking, WSP; physics.md
  §4.6), ``simulator_for``; ``longitudinal_kernel``: its compiled loop.
- ``sensors``: ``SensorSuite``, ``NoiseSpec``, ``sensor_stream``, ``ideal_readings``.
"""
