"""The harness: CLI (``python -m bench``), config check, trial loop, metrics, results, report, logging.

Nothing is imported through the package: callers name the module (``from bench.trial import Trial``),
so ``python -m bench`` starts (and answers a Ctrl-C) before the trial loop's dependencies load.
"""

__all__: list[str] = []
