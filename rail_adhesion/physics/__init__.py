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
- ``speed_profile``: ``SpeedProfile``, ``ProfilePoint`` (the driver's demand along the route,
  v² linear in chainage between points, stops with a dwell; §5.4).
- ``curves``: ``creep_curve_table``, ``write_creep_curves`` (force–creepage curves).
"""
