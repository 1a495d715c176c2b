"""Implementations of the rail-adhesion verbs (argument handling around the core)."""
