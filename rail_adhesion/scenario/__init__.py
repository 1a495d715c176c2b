"""scenario: the scenario file (schema, validation, loading).

Public names (in ``loader``): ``Scenario``, ``SensorSettings``, ``ScenarioError``,
``load_scenario``, ``scenario_from_dict``, ``MIN_RADIUS_M``.
"""
