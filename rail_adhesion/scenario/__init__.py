"""scenario: the scenario file (schema, validation, loading)."""
