"""physics: the wheel–rail contact, the track and the vehicle (docs/physics.md §2–§6); no ROS.

Modules and their main public names:

- ``contact``: ``polach_force``, ``polach_wheel``, ``AdhesionPreset``, ``ContactPatch``,
  ``preset_family``, ``stacked_presets``, ``kalker_coefficients``, ``CONDITIONS``,
  ``CONDITION_CODES``, ``UNKNOWN_CODE`` (the Polach law, Kalker coefficients, presets).
- ``creepage``: ``wheel_creepages``, ``wheel_creepages_on_track``, ``WheelCreepages``.
- ``geometry``: ``ConicalProfile``, ``TabulatedProfile``, ``ContactGeometry``.
- ``track``: ``Track``, ``Section``, ``GeoOrigin``, ``AdhesionMap``, ``AlignmentIrregularity``.
- ``vehicle``: ``Vehicle``, ``load_vehicle``, ``vehicle_from_dict``, ``SensorNoise``,
  ``load_sensor_noise`` (read through :mod:`rail_adhesion.config`).
- ``curves``: ``creep_curve_table``, ``write_creep_curves`` (force–creepage curves).
"""
