"""rail_adhesion: on-board detection of low wheel–rail adhesion in curves.

The core modules (contact, creepage, geometry, track, vehicle, dynamics, sensors, scenario,
estimator, detector, engine) import no ROS; ``rail_adhesion.ros.nodes`` holds the thin rclpy
adapters.
"""

import os as _os

__version__ = "0.1.0"

# One BLAS thread, read when numpy and scipy load OpenBLAS (a process that set the variable,
# or loaded numpy, first keeps its own): the products are small, so threads cost more than
# they save (a response bank's DARE took 10× longer with two threads on a loaded two-core
# machine), and a threaded product's sums depend on how it is split, so the numbers would
# depend on the machine's core count (docs/performance.md, "Speed of the streamed engine,
# third pass").
_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
