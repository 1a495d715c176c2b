"""config: the one reader of every YAML file (schema, units, bounds, one-line errors).

Public names: :class:`ConfigError`; :class:`Reader` (typed, bounded values naming the dotted
key); :class:`Field` and its builders ``number``, ``numbers``, ``integer``, ``boolean``,
``string``, ``mapping`` (a section described as a table, read by :meth:`Reader.section`);
:func:`load_yaml` (bounded: regular files, size, UTF-8, alias expansion, depth) and its parts
:func:`read_text_file`, :func:`parse_yaml`; :func:`clip` (an offending value cut for an error
line); :func:`default_config_dir`.
"""

from rail_adhesion.config.reader import (
    ConfigError,
    Field,
    Reader,
    boolean,
    clip,
    default_config_dir,
    integer,
    load_yaml,
    mapping,
    number,
    numbers,
    parse_yaml,
    read_text_file,
    string,
)

__all__ = ["ConfigError", "Field", "Reader", "boolean", "clip", "default_config_dir", "integer",
           "load_yaml", "mapping", "number", "numbers", "parse_yaml", "read_text_file",
           "string"]
