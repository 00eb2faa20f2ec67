"""Run one configured trial and write its run directory: metrics.json, timeseries.parquet, trial.mcap."""

from __future__ import annotations

import json
import math
import operator
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from bench.deferred_interrupt import deferred_interrupt
from bench.provenance import provenance
from bench.stop_signals import last_stop_signal, signal_name
from bench.trial import INTERRUPTED, Trial, TrialOutcome
from bench.trial_sink import TrialSink
from methods.errors import ConfigError, HarnessError


def run_in_directory(cfg: Mapping[str, Any], run_dir: Path, *, progress: bool = False) -> TrialOutcome:
    """Build the trial (bad config raises `ConfigError`), run it, write its outputs into ``run_dir``.

    A trial that fails (no path, IK infeasible at the start, a backend fault) still writes its
    outputs; its ``metrics.json`` says ``reached_goal: false`` and the reason in ``failure``.
    """
    run_dir.mkdir(parents=True, exist_ok=True)
    try:
        trial = Trial(cfg, run_dir)
    except ConfigError as exc:
        # The command line was checked before any trial started; a combination of sweep values
        # that only fails together still ends as a failed trial, not a crash of the sweep.
        outcome = TrialOutcome(metrics=_failed_metrics(f"bad configuration: {exc}") | provenance())
        write_outputs(run_dir, outcome)
        return outcome
    except Exception as exc:  # noqa: BLE001 - a bug, not bad input: still a row with its reason
        outcome = TrialOutcome(metrics=_failed_metrics(_crash_reason(exc, run_dir)) | provenance())
        write_outputs(run_dir, outcome)
        return outcome
    except KeyboardInterrupt:  # Ctrl-C / SIGTERM while the trial is being built: a result too
        outcome = TrialOutcome(metrics=_failed_metrics(INTERRUPTED) | provenance())
        outcome.metrics["stop_signal"] = signal_name(last_stop_signal())
        with deferred_interrupt():
            write_outputs(run_dir, outcome)
        return outcome
    sinks: list[TrialSink] = []
    try:
        if cfg.get("log_mcap", True):
            from bench.mcap_trial_sink import McapTrialSink

            sinks.append(McapTrialSink(run_dir / "trial.mcap"))
        outcome = trial.run(sinks, progress=progress)
    except HarnessError as exc:
        # A failure the loop could not turn into a result itself (backend start-up, first IK):
        # still a result with a reason, never a crash of the sweep.
        outcome = TrialOutcome(metrics=_failed_metrics(f"{type(exc).__name__}: {exc}"))
        _finish_sinks(sinks, outcome)
    except Exception as exc:  # noqa: BLE001 - a crash inside the trial: a row with its reason, the sweep goes on
        outcome = TrialOutcome(metrics=_failed_metrics(_crash_reason(exc, run_dir)))
        _finish_sinks(sinks, outcome)
    except KeyboardInterrupt:  # Ctrl-C / SIGTERM outside the control loop (which keeps its own record)
        outcome = TrialOutcome(metrics=_failed_metrics(INTERRUPTED))
        _finish_sinks(sinks, outcome)
    outcome.metrics.update(provenance())  # every run's metrics.json says which code and packages made it
    if outcome.interrupted:  # Ctrl-C or SIGTERM (a scheduler): the record says which
        outcome.metrics["stop_signal"] = signal_name(last_stop_signal())
    with deferred_interrupt() as held:
        write_outputs(run_dir, outcome)
    if held.received or outcome.interrupt_pending:
        raise KeyboardInterrupt  # the outputs are complete; now the Ctrl-C may end the process
    return outcome


def write_outputs(run_dir: Path, outcome: TrialOutcome) -> None:
    """Write ``metrics.json`` (NaN as null) and ``timeseries.parquet`` (one row per control step).

    Each file is written beside its name and then renamed, so a reader never sees half a file.
    """
    metrics = run_dir / "metrics.json"
    if outcome.records:
        series = run_dir / "timeseries.parquet"
        write_series(series.with_suffix(".parquet.tmp"), [r.to_row() for r in outcome.records])
        os.replace(series.with_suffix(".parquet.tmp"), series)
    metrics.with_suffix(".json.tmp").write_text(json.dumps(_jsonable(outcome.metrics), indent=2, sort_keys=True) + "\n")
    os.replace(metrics.with_suffix(".json.tmp"), metrics)


def write_series(path: Path, rows: list[dict[str, Any]]) -> None:
    """Write ``rows`` (one dict per step) as Parquet, the table pandas would write for them (``index=False``).

    Columns of bools, of integers, or of numbers with gaps (None, NaN: float64) are built as Arrow
    arrays from NumPy buffers, which does not import pandas (0.2-0.3 s of a single trial's process);
    anything else (text, a key missing from some rows) is written by pandas itself.
    """
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = list(rows[0])
    if any(row.keys() != rows[0].keys() for row in rows):  # pandas fills the gaps: leave it to pandas
        return _write_series_with_pandas(path, rows)
    in_order = operator.itemgetter(*names) if len(names) > 1 else (lambda row: (row[names[0]],))
    columns = [_numeric_column(list(values), np, pa) for values in zip(*map(in_order, rows), strict=True)]
    if any(c is None for c in columns):
        return _write_series_with_pandas(path, rows)
    pq.write_table(pa.Table.from_arrays(columns, names=names), path)
    return None


def _numeric_column(values: list[Any], np: Any, pa: Any) -> Any:
    """An Arrow array of ``values`` as pandas would type them (bool, int64, float64), or None for another type.

    The values are told apart by the set of their types (a handful per column), which is what
    ``isinstance`` on every value would decide, at a fraction of its cost.
    """
    n = len(values)
    types = set(map(type, values))
    bools = {t for t in types if issubclass(t, bool | np.bool_)}
    if bools == types:
        bits = np.packbits(np.asarray(values, dtype=bool), bitorder="little")
        return pa.Array.from_buffers(pa.bool_(), n, [None, pa.py_buffer(bits)])
    if bools:
        return None
    if all(issubclass(t, int | np.integer) for t in types):
        data = np.asarray(values, dtype=np.int64)
        return pa.Array.from_buffers(pa.int64(), n, [None, pa.py_buffer(data)])
    if all(t is type(None) or issubclass(t, int | float | np.integer | np.floating) for t in types):
        if type(None) in types:
            values = [np.nan if v is None else v for v in values]
        data = np.asarray(values, dtype=np.float64)
        gaps = np.isnan(data)  # pandas stores NaN as null
        valid = pa.py_buffer(np.packbits(~gaps, bitorder="little")) if gaps.any() else None
        return pa.Array.from_buffers(pa.float64(), n, [valid, pa.py_buffer(data)], null_count=int(gaps.sum()))
    return None


def _write_series_with_pandas(path: Path, rows: list[dict[str, Any]]) -> None:
    import pandas as pd

    pd.DataFrame(rows).to_parquet(path, index=False)


#: The file a crashed trial's traceback is kept in (its row says ``crashed: <error>; see ...``).
CRASH_TRACEBACK = "crash_traceback.txt"


def _crash_reason(exc: BaseException, run_dir: Path) -> str:
    """``crashed: KeyError: 'x' (traceback in crash_traceback.txt)``, the traceback written beside."""
    import traceback

    where = ""
    try:
        (run_dir / CRASH_TRACEBACK).write_text("".join(traceback.format_exception(exc)))
        where = f" (traceback in {CRASH_TRACEBACK})"
    except OSError:
        pass
    return f"crashed: {type(exc).__name__}: {exc}{where}"


def _finish_sinks(sinks: list[TrialSink], outcome: TrialOutcome) -> None:
    """Close each sink with the failed trial's metrics; a sink that fails to close is left as it is."""
    for sink in sinks:
        try:
            sink.finish(outcome.metrics)
        except Exception:  # noqa: BLE001 - the metrics.json and the row matter more than the log
            pass


def _failed_metrics(reason: str) -> dict[str, Any]:
    return {"reached_goal": False, "failure": reason, "steps": 0, "duration_s": 0.0}


def _jsonable(metrics: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in metrics.items():
        if isinstance(value, float) and not math.isfinite(value):
            out[key] = None
        elif hasattr(value, "item"):
            out[key] = value.item()
        else:
            out[key] = value
    return out
