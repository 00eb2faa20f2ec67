"""Paper-style tables and figures from a sweep's results: ``python -m bench.report DIR``."""

from bench.report.report_builder import NoResultsError, build_report

__all__ = ["NoResultsError", "build_report"]
