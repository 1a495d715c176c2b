"""Call a compiled kernel's machine code directly, with named records as arguments.

A numba dispatcher finds the compiled version of a function for the types of its arguments on
every call. For a record (a NamedTuple of arrays) it types each field in Python, which costs
more than a per-stamp kernel's arithmetic (≈ 5 µs for two records of five fields against
≈ 2 µs for the whole call). :class:`DirectCall` pays that once per combination of argument
*objects* (their ids, one tuple: no loop over the arguments in Python): the first time a
combination is passed its numba types are checked against the compiled version's signature;
from then on the call goes straight to that version's entry point.

This is safe because a checked object cannot change type: a NamedTuple's fields are fixed and
an array keeps its dtype, dimensions and layout (callers fill buffers in place and make new
records when an array is replaced). The entry point itself checks nothing — an array of the
wrong dtype or dimension would be read as raw memory — so any argument that has not been
checked, or whose type differs from the signature, goes through the dispatcher instead.
"""

from __future__ import annotations

from typing import Any

__all__ = ["DirectCall"]

_MAX_CHECKED = 256  # checked argument combinations kept (a stream has a handful)


class DirectCall:
    """``DirectCall(kernel)(*args)`` is ``kernel(*args)`` (a ``numba.njit`` dispatcher), with
    the type look-up done once per combination of argument objects (module docstring)."""

    def __init__(self, dispatcher: Any) -> None:
        self.dispatcher = dispatcher
        self._entry = None
        self._types: tuple = ()
        self._checked: dict[tuple, tuple] = {}  # ids of the arguments → the arguments

    def __call__(self, *args):
        if tuple(map(id, args)) in self._checked:
            return self._entry(*args)
        return self._check(args)

    def _check(self, args: tuple):
        """Through the dispatcher (which compiles or loads the version for these types); the
        combination is checked when its types are the entry point's."""
        disp = self.dispatcher
        types = tuple(disp.typeof_pyval(a) for a in args)
        result = disp(*args)
        if self._entry is None:
            self._entry = disp.overloads[types].entry_point
            self._types = types
        if types == self._types:
            if len(self._checked) >= _MAX_CHECKED:
                self._checked.clear()
            self._checked[tuple(map(id, args))] = args  # held, so that no id is reused
        return result
