"""config: the one reader of every YAML file (schema, units, bounds, one-line errors)."""

from rail_adhesion.config.reader import ConfigError, Reader, default_config_dir, load_yaml

__all__ = ["ConfigError", "Reader", "default_config_dir", "load_yaml"]
