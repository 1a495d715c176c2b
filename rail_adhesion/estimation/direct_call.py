"""Call a compiled kernel's machine code directly, with named records as arguments.

A numba dispatcher finds the compiled version of a function for the types of its arguments on
every call. For a record (a NamedTuple of arrays) it types each field in Python, which costs
more than a per-stamp kernel's arithmetic (≈ 5 µs for two records of five fields against
≈ 2 µs for the whole call). :class:`DirectCall` pays that once per argument *object*: the first
time an object is passed at a position its numba type is checked against the compiled
version's signature; from then on the call goes straight to that version's entry point.

This is safe because a checked object cannot change type: a NamedTuple's fields are fixed and
an array keeps its dtype, dimensions and layout (callers fill buffers in place and make new
records when an array is replaced). The entry point itself checks nothing — an array of the
wrong dtype or dimension would be read as raw memory — so any argument that has not been
checked, or whose type differs from the signature, goes through the dispatcher instead.
"""

from __future__ import annotations

from typing import Any

__all__ = ["DirectCall"]

_MAX_CHECKED = 256  # checked objects kept per argument position (a stream has a handful)


class DirectCall:
    """``DirectCall(kernel)(*args)`` is ``kernel(*args)`` (a ``numba.njit`` dispatcher), with
    the type look-up done once per argument object (module docstring)."""

    def __init__(self, dispatcher: Any) -> None:
        self.dispatcher = dispatcher
        self._entry = None
        self._types: tuple = ()
        self._checked: list[dict[int, Any]] = []

    def __call__(self, *args):
        checked = self._checked
        if len(args) == len(checked):
            for position, arg in zip(checked, args, strict=True):
                if id(arg) not in position:
                    break
            else:
                return self._entry(*args)
        return self._check(args)

    def _check(self, args: tuple):
        """Through the dispatcher (which compiles or loads the version for these types); the
        arguments join the checked ones when their types are the entry point's."""
        disp = self.dispatcher
        types = tuple(disp.typeof_pyval(a) for a in args)
        result = disp(*args)
        if self._entry is None or len(types) != len(self._types):
            self._entry = disp.overloads[types].entry_point
            self._types = types
            self._checked = [{} for _ in args]
        if types == self._types:
            for position, arg in zip(self._checked, args, strict=True):
                if len(position) >= _MAX_CHECKED:
                    position.clear()
                position[id(arg)] = arg  # held, so that its id is not reused
        return result
