"""Coordination of the two robots: sync policies and the leader role."""

__all__: list[str] = []
