"""The offline engine: scenario → truth → sensors (→ estimator → detector) in one loop, no ROS.

The ROS engine moves the same values through topics; both call the same core, so for a given
scenario they produce the same numbers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from rail_adhesion.dynamics import Simulator, TruthRecord
from rail_adhesion.scenario import Scenario
from rail_adhesion.sensors import SensorSuite


@dataclass
class SimulationRun:
    """Truth and sensor readings of one scenario at the sensor rate."""

    scenario: Scenario
    truth: TruthRecord
    readings: dict[str, np.ndarray]
    sensor_variances: dict[str, float] = field(default_factory=dict)


def simulate(scenario: Scenario, progress: Callable[[float], None] | None = None
             ) -> SimulationRun:
    """Integrate the scenario's route and read every sensor at every sample.

    ``progress`` is called with the fraction done (0..1) every ~2 % of the route.
    """
    simulator = Simulator.from_scenario(scenario)
    sensors = SensorSuite.from_scenario(scenario)
    n = simulator.n_samples
    samples = []
    every = max(1, n // 50)
    for k, sample in enumerate(simulator):
        samples.append(sample)
        if progress is not None and k % every == 0:
            progress(k / n)
    truth = TruthRecord.from_samples(samples)
    readings = sensors.measure(truth)
    variances = {name: spec.white_std**2 for name, spec in sensors.specs.items()}
    if progress is not None:
        progress(1.0)
    return SimulationRun(scenario, truth, readings, variances)
