"""Paper-style tables and figures from a sweep's results: ``python -m bench.report DIR``.

The exported names load on first access (PEP 562): the end-of-sweep callback imports
`bench.report.report_groups` alone, without the report's SciPy and matplotlib.
"""

import importlib
from typing import Any

__all__ = ["NoResultsError", "build_report"]


def __getattr__(name: str) -> Any:
    """An exported name, `bench.report.report_builder` imported on first access."""
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module("bench.report.report_builder"), name)
    globals()[name] = value
    return value
