"""The one configuration reader (rail_adhesion.config): section tables, lists, null, the
one-line error naming the dotted key."""

from __future__ import annotations

import array
import math

import pytest

from rail_adhesion.config import (
    ConfigError,
    Reader,
    boolean,
    integer,
    mapping,
    number,
    numbers,
    string,
)

TABLE = {
    "length_m": number(gt=0.0, unit="m"),
    "count": integer(ge=1),
    "on": boolean(default=True),
    "kind": string(("a", "b")),
    "family": string(nullable=True),
    "weights": numbers(length=3, ge=0.0),
    "extra": mapping(default={}),
}
GOOD = {"length_m": 2, "count": 3, "kind": "b", "family": None, "weights": [1, 0.5, 0]}


def read(value):
    return Reader("x.yaml").section(value, "sec", TABLE)


def test_section_reads_types_and_fills_defaults():
    got = read(GOOD)
    assert got == {"length_m": 2.0, "count": 3, "on": True, "kind": "b", "family": None,
                   "weights": (1.0, 0.5, 0.0), "extra": {}}
    assert isinstance(got["length_m"], float) and isinstance(got["count"], int)


@pytest.mark.parametrize("change,message", [
    ({"length_m": 0}, "x.yaml: sec.length_m: must be > 0 m (got 0)"),
    ({"count": 0}, "x.yaml: sec.count: must be >= 1 (got 0)"),
    ({"count": True}, "x.yaml: sec.count: must be an integer (got bool True)"),
    ({"kind": "c"}, "x.yaml: sec.kind: must be one of a, b (got 'c')"),
    ({"on": "yes"}, "x.yaml: sec.on: must be true or false (got 'yes')"),
    ({"weights": [1, 2]}, "x.yaml: sec.weights: must hold 3 numbers (got 2: [1, 2])"),
    ({"weights": [1, -1, 0]}, "x.yaml: sec.weights[1]: must be >= 0 (got -1)"),
    ({"weights": "123"}, "x.yaml: sec.weights: must be a list of numbers (got string '123')"),
    ({"extra": [1]}, "x.yaml: sec.extra: must be a mapping (got list)"),
    ({"colour": 1}, "x.yaml: sec.colour: unknown key (allowed: count, extra, family, kind, "
                    "length_m, on, weights)"),
])
def test_bad_value_names_the_key_in_one_line(change, message):
    with pytest.raises(ConfigError) as info:
        read({**GOOD, **change})
    assert str(info.value) == message


def test_missing_required_key():
    d = dict(GOOD)
    del d["count"]
    with pytest.raises(ConfigError, match=r"^x.yaml: sec.count: missing required key$"):
        read(d)


def test_numbers_take_any_sequence_and_infinity_only_when_asked():
    rd = Reader("p")
    assert rd.numbers(array.array("d", [1.0, 2.0]), "k", length=2) == (1.0, 2.0)
    assert rd.numbers([-math.inf, 3], "k", finite=False) == (-math.inf, 3.0)
    with pytest.raises(ConfigError, match=r"k\[0\]: must be finite"):
        rd.numbers([math.inf, 3], "k")
    with pytest.raises(ConfigError, match=r"k\[1\]: must be a number"):
        rd.numbers([0, math.nan], "k", finite=False)


def test_choice_is_a_string_from_the_list():
    rd = Reader("p")
    assert rd.choice("low", "k", ("low", "high")) == "low"
    with pytest.raises(ConfigError, match=r"^p: k: must be one of low, high"):
        rd.choice("medium", "k", ("low", "high"))


def test_a_file_read_again_is_a_fresh_copy_and_a_changed_file_is_read_anew(tmp_path):
    """Parsed files are kept by their text: what a caller changes in one load is not in the
    next, and a file whose text changed gives the new values."""
    from rail_adhesion.config import load_yaml

    path = tmp_path / "c.yaml"
    path.write_text("a: {b: [1, 2]}\n")
    first = load_yaml(path)
    first["a"]["b"].append(3)
    assert load_yaml(path) == {"a": {"b": [1, 2]}}
    path.write_text("a: {b: [4]}\n")
    assert load_yaml(path) == {"a": {"b": [4]}}
    path.write_text("a: 1\na: 2\n")
    with pytest.raises(ConfigError, match="duplicate key"):
        load_yaml(path)


def test_the_compiled_parser_reads_every_packaged_file_as_the_python_loader():
    """The fast path (libyaml, bounds checked on its events) gives what the bounded Python
    loader gives for every configuration and scenario file; aliases, too deep a nesting and
    duplicate keys go to the Python loader (its errors and alias bounds)."""
    from pathlib import Path

    from rail_adhesion.config import default_config_dir, reader

    if reader._FastLoader is None:
        pytest.skip("PyYAML without libyaml")
    config = default_config_dir()
    files = sorted(config.glob("*.yaml")) + sorted((config / "scenarios").rglob("*.yaml"))
    assert len(files) > 20
    for path in files:
        text = reader.read_text_file(Path(path))
        loader = reader._Loader(text)
        try:
            expected = loader.get_single_data()
        finally:
            loader.dispose()
        assert repr(reader._fast_parse(text)) == repr(expected), path
    for text in ("a: &x [1]\nb: *x\n", "a: 1\na: 2\n", "[" * 70 + "]" * 70,
                 "a: 1" + "0" * 500 + "\n"):
        assert reader._fast_parse(text) is reader._NOT_PARSED
