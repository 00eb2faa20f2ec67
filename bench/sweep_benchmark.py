"""Time one sweep run in parallel (warm or joblib launcher) and sequentially (basic launcher), then its report.

``python -m bench.sweep_benchmark`` runs ``python -m bench -m method=png,rrt,mpc seed='range(10)' sim=kinematic``
(30 kinematic trials) twice, into ``<out>/<launcher>`` and ``<out>/sequential``, checks that both
sweeps produced the same trials with the same results (parallel trials must not change a
result), times ``python -m bench.report`` on the parallel sweep and prints, with the load average
beside each sweep::

    capacity    2.02x: 2 CPU burners side by side get that much more CPU than one alone
    warm           7.4 s   30 trials (2 jobs); trials' own 8.3 s; beyond them 0.109 s a trial; CPU 12.8 s  load 1.30
    sequential    13.1 s   30 trials; trials' own 8.2 s; beyond them 0.162 s a trial; CPU 13.1 s  load 1.35
    capacity    1.86x after the sweeps
    speed-up    1.76x (sequential / warm); 91% of the machine's parallel capacity meanwhile
    results     identical (timing metrics aside)
    report         6.4 s   (exit 0)

(an example from 2 cores with light other work; the README's Speed section gives the measured ranges.)

The capacity line says how much a second process gains on this machine now: on cores shared
with other work it can be near 1x, and no launcher gains more than it.
"Beyond them" is the sweep's wall time less the trials' own ``wall_time_s`` (divided among the
workers for a parallel sweep), per trial: what the harness costs around the trials. "CPU" is
the CPU time of the sweep's processes (workers included), which other work on the machine
changes far less than the wall time: two versions of the harness compare on it.
``--launcher joblib`` times Hydra's joblib launcher instead of the warm one.
Exit status 0 when both sweeps completed (whatever the speed-up), 1 otherwise.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from bench.results_table import ResultsError, load_results

__all__ = ["SweepTiming", "compare_tables", "main", "run_sweep"]

#: Prefixes of metrics that measure the machine (compute times), not the trial.
_TIMING_PREFIXES = ("wall_time", "control_time", "ik_time", "ik_leader_time", "ik_follower_time", "planning_time",
                    "mpc_time", "solve_time", "real_time")


@dataclass(frozen=True)
class SweepTiming:
    """One timed sweep.

    Attributes:
        launcher: ``"warm"``, ``"joblib"`` or ``"basic"``.
        sweep_dir: Where the sweep wrote its runs and table.
        wall_s: Wall time of the whole ``python -m bench -m`` process [s].
        returncode: Its exit status.
        trials: Rows in its results table.
        own_s: The trials' own wall times (``wall_time_s``) summed [s].
        jobs: Worker processes (1 for the basic launcher).
        load: One-minute load average just before the sweep started.
        cpu_s: CPU time of the sweep's processes (its own, its workers') [s]: unlike the wall time,
            barely changed by other work on the machine, so two versions compare on it.
    """

    launcher: str
    sweep_dir: Path
    wall_s: float
    returncode: int
    trials: int
    own_s: float = float("nan")
    jobs: int = 1
    load: float = float("nan")
    cpu_s: float = float("nan")

    @property
    def beyond_s(self) -> float:
        """Per trial, the sweep's wall time beyond the trials' own, the latter shared among the workers [s]."""
        return (self.wall_s - self.own_s / self.jobs) / self.trials if self.trials else float("nan")

    def line(self, label: str) -> str:
        """One printed line: wall, trials, their own time, what is beyond it, the load."""
        jobs = f" ({self.jobs} jobs)" if self.launcher != "basic" else ""
        return (f"{label:<11} {self.wall_s:6.1f} s   {self.trials} trials{jobs}; trials' own {self.own_s:.1f} s; "
                f"beyond them {self.beyond_s:.3f} s a trial; CPU {self.cpu_s:.1f} s  load {self.load:.2f}  "
                f"-> {self.sweep_dir}")


def run_sweep(sweep_dir: Path, *, methods: Sequence[str], seeds: int, jobs: int | None,
              overrides: Sequence[str] = (), blas_threads: int | None = 1, launcher: str = "joblib") -> SweepTiming:
    """Run the sweep with ``launcher`` (``warm`` or ``joblib``, ``jobs`` workers) or, with ``jobs=None``, sequentially.

    ``blas_threads`` caps the BLAS/OpenMP threads of the trial processes (``None``: library default).
    One thread each is the fair comparison: otherwise a "sequential" sweep whose MPC trials run
    multi-threaded BLAS already uses every core, while joblib's workers get one thread each.
    """
    command = [sys.executable, "-m", "bench", "-m", f"method={','.join(methods)}", f"seed=range({seeds})",
               f"hydra.sweep.dir={sweep_dir}", "progress=false", *overrides]
    if jobs is not None:
        command += [f"hydra/launcher={launcher}", f"hydra.launcher.n_jobs={jobs}"]
    env = dict(os.environ)
    if blas_threads is not None:
        for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            env[name] = str(blas_threads)
    load = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    tic = time.perf_counter()
    done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=False,
                          env=env)
    wall = time.perf_counter() - tic
    after = resource.getrusage(resource.RUSAGE_CHILDREN)  # the sweep waited for its workers: theirs included
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    if done.returncode != 0:
        tail = done.stderr.strip().splitlines()[-3:]
        print(f"sweep_benchmark: {' '.join(command)} failed ({done.returncode}): {' / '.join(tail)}",
              file=sys.stderr)
    trials, own = 0, float("nan")
    try:
        if sweep_dir.is_dir():
            table = load_results(sweep_dir)
            trials, own = len(table), float(table["wall_time_s"].sum())
    except (ResultsError, KeyError) as exc:
        print(f"sweep_benchmark: {exc}", file=sys.stderr)
    return SweepTiming(launcher if jobs is not None else "basic", sweep_dir, wall, done.returncode, trials, own,
                       jobs or 1, load, cpu)


#: A pure-Python CPU burner (about 1 s of one core): the machine's parallel capacity is measured with it.
_BURN = ("import time\nt = time.perf_counter()\nx = 0\nfor i in range(15_000_000): x += i\n"
         "print(time.perf_counter() - t)")


def parallel_capacity(jobs: int = 2) -> float:
    """How many times more CPU ``jobs`` processes side by side get than one alone, now (``jobs`` on idle cores).

    On a machine shared with other work the parallel launcher can gain no more than this; the
    speed-up is printed beside it (and as a fraction of it).
    """
    def burn(n: int) -> float:
        procs = [subprocess.Popen([sys.executable, "-c", _BURN], stdout=subprocess.PIPE, text=True) for _ in range(n)]
        return max(float(p.communicate()[0]) for p in procs)

    alone = burn(1)
    return jobs * alone / burn(jobs)


def compare_tables(a: pd.DataFrame, b: pd.DataFrame) -> list[str]:
    """Differences between two sweeps' results other than timing (empty when they agree)."""
    keys = [c for c in ("method", "seed") if c in a.columns and c in b.columns]
    if not keys:
        return ["no method/seed columns to match trials on"]
    a = a.sort_values(keys).reset_index(drop=True)
    b = b.sort_values(keys).reset_index(drop=True)
    if len(a) != len(b) or not a[keys].equals(b[keys]):
        return [f"different trials: {len(a)} vs {len(b)}"]
    problems = []
    for column in sorted(set(a.columns) & set(b.columns)):
        if column.startswith(_TIMING_PREFIXES) or column in ("run_dir", "run_subdir", "git_commit"):
            continue
        x, y = a[column], b[column]
        if pd.api.types.is_numeric_dtype(x) and pd.api.types.is_numeric_dtype(y) and not pd.api.types.is_bool_dtype(x):
            same = np.allclose(x.to_numpy(float), y.to_numpy(float), rtol=1e-9, atol=1e-12, equal_nan=True)
        else:
            same = x.astype(str).equals(y.astype(str))
        if not same:
            problems.append(f"column {column} differs")
    return problems


def main(argv: list[str] | None = None) -> int:
    """Run both sweeps and the report, print the timings and the speed-up."""
    parser = argparse.ArgumentParser(prog="python -m bench.sweep_benchmark", description=__doc__.split("\n\n")[0])
    parser.add_argument("--methods", default="png,rrt,mpc", help="comma-separated methods (default png,rrt,mpc)")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 per method (default 10)")
    parser.add_argument("--jobs", type=int, default=2, help="parallel workers (default 2)")
    parser.add_argument("--launcher", choices=("warm", "joblib"), default="warm",
                        help="the parallel sweep's Hydra launcher (default warm)")
    parser.add_argument("--out", type=Path, default=None, help="directory for both sweeps (default: a temp dir)")
    parser.add_argument("--skip-sequential", action="store_true", help="time only the parallel sweep")
    parser.add_argument("--blas-threads", type=int, default=1,
                        help="BLAS/OpenMP threads per trial process, 0 for the library default (default 1)")
    parser.add_argument("overrides", nargs="*",
                        help="extra overrides for every trial (sim=kinematic unless a sim= is given)")
    args = parser.parse_args(argv)
    if not any(o.lstrip("+~").startswith("sim=") for o in args.overrides):
        args.overrides = ["sim=kinematic", *args.overrides]
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    out = args.out if args.out is not None else Path(tempfile.mkdtemp(prefix="sweep_benchmark_"))
    out.mkdir(parents=True, exist_ok=True)
    expected = len(methods) * args.seeds
    print(f"load avg    {os.getloadavg()[0]:.2f} at start ({os.cpu_count()} CPUs); "
          f"BLAS threads per trial: {args.blas_threads or 'default'}")

    threads = args.blas_threads if args.blas_threads > 0 else None
    capacity = [parallel_capacity(args.jobs)]
    print(f"capacity    {capacity[0]:.2f}x: {args.jobs} CPU burners side by side get that much more CPU than one alone")
    parallel = run_sweep(out / args.launcher, methods=methods, seeds=args.seeds, jobs=args.jobs,
                         overrides=args.overrides, blas_threads=threads, launcher=args.launcher)
    print(parallel.line(args.launcher))
    ok = parallel.returncode == 0 and parallel.trials == expected
    if not args.skip_sequential:
        sequential = run_sweep(out / "sequential", methods=methods, seeds=args.seeds, jobs=None,
                               overrides=args.overrides, blas_threads=threads)
        print(sequential.line("sequential"))
        ok &= sequential.returncode == 0 and sequential.trials == expected
        capacity.append(parallel_capacity(args.jobs))
        speed_up = sequential.wall_s / parallel.wall_s
        print(f"capacity    {capacity[1]:.2f}x after the sweeps")
        print(f"speed-up    {speed_up:.2f}x (sequential / {args.launcher}); "
              f"{speed_up / statistics.mean(capacity):.0%} of the machine's parallel capacity meanwhile")
        if ok:
            problems = compare_tables(load_results(parallel.sweep_dir), load_results(sequential.sweep_dir))
            print("results     identical (timing metrics aside)" if not problems
                  else "results     DIFFER: " + "; ".join(problems))
            ok &= not problems
    tic = time.perf_counter()
    report = subprocess.run([sys.executable, "-m", "bench.report", str(parallel.sweep_dir)], capture_output=True,
                            text=True, check=False)
    print(f"report      {time.perf_counter() - tic:6.1f} s   (exit {report.returncode}) "
          f"-> {parallel.sweep_dir / 'report'}")
    ok &= report.returncode == 0
    print(f"load avg    {os.getloadavg()[0]:.2f} at the end")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
