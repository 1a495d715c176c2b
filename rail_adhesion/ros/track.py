"""The track the estimator and detector nodes read κ and θ_c from: the scenario's database, or
(parameter ``track_source`` matched / on_board, the replay's ``--track-source`` /
``--no-track-database``) the on-board estimate built from the replayed bag's own odometry and
suspended-mass IMU, by the offline replay's code (pipeline/replay.py ``track_of_bag``), so that
both engines read the same track (docs/estimator.md §7.11)."""

from __future__ import annotations

import math

from rail_adhesion.estimation.track_matching import SOURCES
from rail_adhesion.pipeline.replay import track_of_bag

#: the nodes' track parameters: {name: (default, description)}
TRACK_PARAMETERS = {
    "track_source": ("database", "where κ and θ_c are read: database (the scenario's, as "
                                 "stored), matched (the database aligned with the on-board "
                                 "estimate) or on_board (no track database: the on-board "
                                 "estimate alone), estimator.md §7.11"),
    "track_bag": ("", "with track_source matched or on_board: the bag being replayed, whose "
                      "odometry and suspended-mass IMU give the on-board estimate"),
    "track_start_offset_s": (0.0, "[s] with track_bag: the replay's start offset (the on-board "
                                  "estimate is built from the same stamps)"),
}


def node_track(params: dict, scenario):
    """(track, run) of the validated track parameters: the database and None, or the on-board
    track and the bag's readings as a run (``run._track``: source, track, profile, match)."""
    source = params["track_source"]
    if source not in SOURCES:
        raise ValueError(f"parameter track_source: one of {', '.join(SOURCES)} (got {source!r})")
    offset = float(params["track_start_offset_s"])
    if not (math.isfinite(offset) and offset >= 0):
        raise ValueError(f"parameter track_start_offset_s: must be >= 0 (got {offset})")
    if source == "database":
        return scenario.database_track, None
    if not params["track_bag"]:
        raise ValueError(f"parameter track_bag: required with track_source {source}")
    run = track_of_bag(params["track_bag"], scenario, source, offset)
    return run._track[1], run
