"""rail_adhesion: on-board detection of low wheel–rail adhesion in curves.

The core modules (contact, creepage, geometry, track, vehicle, dynamics, sensors, scenario,
estimator, detector, engine) import no ROS; ``rail_adhesion.ros.nodes`` holds the thin rclpy
adapters.
"""

import os as _os
import sys as _sys

__version__ = "0.1.0"

# One BLAS thread, read when numpy and scipy load OpenBLAS (a process that set the variable,
# or loaded numpy, first keeps its own): the products are small, so threads cost more than
# they save (a response bank's DARE took 10× longer with two threads on a loaded two-core
# machine), and a threaded product's sums depend on how it is split, so the numbers would
# depend on the machine's core count (docs/performance.md, "Speed of the streamed engine,
# third pass").
_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


class _NumbaWithoutCoverage:
    """numba imports ``coverage`` whenever it is installed (a test dependency), only to report
    compiled lines to a coverage session that is already running; that import was ≈ 0.2 s of
    CPU of every command's start-up on a loaded two-core machine (docs/performance.md, "Speed
    of the streamed engine, fourth pass"). While numba's coverage module initialises, this
    finder answers that ``coverage`` is not there; a process that imported coverage first (a
    coverage session) keeps it, and any later ``import coverage`` finds it as usual."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        if name == "coverage":
            support = _sys.modules.get("numba.misc.coverage_support")
            if getattr(getattr(support, "__spec__", None), "_initializing", False):
                raise ModuleNotFoundError("coverage is not loaded for numba", name=name)
        return None


_sys.meta_path.insert(0, _NumbaWithoutCoverage)
