"""The network map of low adhesion: events of many runs merged into sites (docs/network.md)."""
