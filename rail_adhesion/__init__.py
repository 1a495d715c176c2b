"""rail_adhesion: on-board detection of low wheel–rail adhesion in curves.

The core modules (contact, creepage, geometry, track, vehicle, dynamics, sensors, scenario,
estimator, detector, engine) import no ROS; ``rail_adhesion.ros.nodes`` holds the thin rclpy
adapters.
"""

__version__ = "0.1.0"
