"""DirectCall: a compiled kernel called through its entry point once each argument object was
checked against the compiled signature, and through the dispatcher otherwise."""

from typing import NamedTuple

import numba
import numpy as np

from rail_adhesion.estimation.direct_call import DirectCall


class Pair(NamedTuple):
    a: np.ndarray
    k: int


@numba.njit(cache=False)
def _kernel(pair, out):
    out[0] = pair.a.sum() * pair.k
    out[1] = pair.a.ndim


class _Counting:
    """The dispatcher, counting the calls that go through it."""

    def __init__(self, disp):
        self.disp, self.calls = disp, 0
        self.typeof_pyval, self.overloads = disp.typeof_pyval, disp.overloads

    def __call__(self, *args):
        self.calls += 1
        return self.disp(*args)


def test_checked_records_go_straight_to_the_entry_point():
    counting = _Counting(_kernel)
    call = DirectCall(counting)
    pair, out = Pair(np.array([1.0, 2.0, 3.0]), 2), np.zeros(2)
    for _ in range(5):
        call(pair, out)
        assert out[0] == 12.0  # (1 + 2 + 3) · 2
    assert counting.calls == 1  # the first call only
    pair.a[:] = (4.0, 5.0, 6.0)  # filled in place: the same object, the new values
    call(pair, out)
    assert out[0] == 30.0 and counting.calls == 1


def test_an_unchecked_or_differently_typed_argument_goes_through_the_dispatcher():
    counting = _Counting(_kernel)
    call = DirectCall(counting)
    out = np.zeros(2)
    call(Pair(np.ones(3), 1), out)
    # an int64 array or a 2-D array read through the float64 1-D entry point would be raw
    # memory: they must reach the dispatcher, which compiles their own version
    call(Pair(np.arange(4, dtype=np.int64), 3), out)
    assert out.tolist() == [18.0, 1.0]
    call(Pair(np.ones((2, 2)), 1), out)
    assert out.tolist() == [4.0, 2.0]
    assert counting.calls == 3
    other = Pair(np.full(2, 0.5), 4)  # a new object of the entry point's types
    call(other, out)
    call(other, out)
    assert out[0] == 4.0 and counting.calls == 4
