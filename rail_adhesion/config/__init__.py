"""config: the one reader of every YAML file (schema, units, bounds, one-line errors).

Public names: :class:`ConfigError`; :class:`Reader` (typed, bounded values naming the dotted
key); :class:`Field` and its builders ``number``, ``numbers``, ``integer``, ``boolean``,
``string``, ``mapping`` (a section described as a table, read by :meth:`Reader.section`);
:func:`load_yaml`; :func:`default_config_dir`.
"""

from rail_adhesion.config.reader import (
    ConfigError,
    Field,
    Reader,
    boolean,
    default_config_dir,
    integer,
    load_yaml,
    mapping,
    number,
    numbers,
    string,
)

__all__ = ["ConfigError", "Field", "Reader", "boolean", "default_config_dir", "integer",
           "load_yaml", "mapping", "number", "numbers", "string"]
