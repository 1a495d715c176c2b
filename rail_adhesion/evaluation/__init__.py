"""Offline evaluation of the estimator against the simulator's truth (domain.md §9.2)."""
