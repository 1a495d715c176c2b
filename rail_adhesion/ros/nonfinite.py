"""The last guard before publication: no NaN or ±inf leaves a node, except in the fields whose
message definition gives NaN a meaning."""

from __future__ import annotations

import math

import numpy as np

from rail_adhesion.io.messages import LONGITUDINAL_FIELDS

#: Fields whose message definition gives NaN a meaning ("not fitted", "no geographic origin").
DOCUMENTED_NAN = frozenset({"slope_ratio_lateral", "slope_ratio_longitudinal", "min_slope_ratio",
                            "latitude_deg", "longitude_deg", "end_latitude_deg",
                            "end_longitude_deg", "response_log_likelihood", "response_nis",
                            *LONGITUDINAL_FIELDS})


_FLOAT_TYPES = ("double", "float")
_float_field_cache: dict[tuple[type, frozenset], tuple[list[str], list[str]]] = {}


def _float_fields(cls, allowed: frozenset) -> tuple[list[str], list[str]]:
    """(scalar, array) floating-point top-level fields of a message class, from its type map
    (cached: the check runs on every published estimate)."""
    key = (cls, allowed)
    if key not in _float_field_cache:
        scalars, arrays = [], []
        for name, typ in cls.get_fields_and_field_types().items():
            if name in allowed:
                continue
            base = typ.split("[")[0].removeprefix("sequence<").rstrip(">").split(",")[0]
            if base in _FLOAT_TYPES:
                (arrays if ("[" in typ or typ.startswith("sequence<")) else scalars).append(name)
        _float_field_cache[key] = (scalars, arrays)
    return _float_field_cache[key]


def nonfinite_fields(msg, allowed: frozenset = DOCUMENTED_NAN) -> list[str]:
    """Names of the floating-point fields of ``msg`` (scalars and arrays, top level) that hold
    NaN or ±inf, except the ``allowed`` ones whose definition documents NaN."""
    scalars, arrays = _float_fields(type(msg), allowed)
    bad = [n for n in scalars if not math.isfinite(getattr(msg, n))]
    for n in arrays:
        value = getattr(msg, n)
        if len(value) and not np.isfinite(np.asarray(value, float)).all():
            bad.append(n)
    return bad


class NonfiniteScreen:
    """:func:`nonfinite_fields` on a message's numbers before they are encoded, flat as
    :meth:`rail_adhesion.io.cdr.MessageCodec.encode_flat` takes them: ``names[i]`` has
    ``sizes[i]`` numbers; integers and flags count as finite.

    Screened first by one sum of the checked numbers per run of checked fields (finite
    unless one of them is NaN/±inf or the sum overflows); only then field by field."""

    def __init__(self, names, sizes, allowed: frozenset = DOCUMENTED_NAN) -> None:
        if len(names) != len(sizes):
            raise ValueError(f"{len(names)} names for {len(sizes)} sizes")
        self._fields: list[tuple[str, int, int]] = []  # checked: (name, first, end)
        self._runs: list[list[int]] = []  # [first, end) of consecutive checked fields
        at = 0
        for name, size in zip(names, sizes, strict=True):
            if name not in allowed:
                self._fields.append((name, at, at + size))
                if self._runs and self._runs[-1][1] == at:
                    self._runs[-1][1] = at + size
                else:
                    self._runs.append([at, at + size])
            at += size
        self.size = at

    def __call__(self, numbers) -> list[str]:
        """Names of the checked fields holding NaN or ±inf ([] if none)."""
        total = 0.0
        for lo, hi in self._runs:
            total += sum(numbers[lo:hi])
        if math.isfinite(total):
            return []
        return [name for name, lo, hi in self._fields
                if not all(map(math.isfinite, numbers[lo:hi]))]
