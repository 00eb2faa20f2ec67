"""The algorithms, free of I/O and of any simulator: planning, base tracking, synchronisation, IK."""

__all__: list[str] = []
