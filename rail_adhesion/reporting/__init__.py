"""reporting: what a recorded run shows.

- ``report``: ``write_report`` (plots, summary.json and summary.txt in the run directory).
- ``summary``: ``print_summary``, ``final_events`` (a short text summary of a bag).
"""
