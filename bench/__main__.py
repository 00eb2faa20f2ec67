"""``python -m bench``: run one trial (or, with ``-m``, a sweep) of the transport harness."""

from __future__ import annotations

from bench.stop_signals import quiet_until_run

quiet_until_run()  # a Ctrl-C during the imports or the config check: one line, exit 130, no traceback

import os  # noqa: E402
import sys  # noqa: E402
import threading  # noqa: E402
from pathlib import Path  # noqa: E402

import hydra  # noqa: E402
from hydra.core.hydra_config import HydraConfig  # noqa: E402
from hydra.types import RunMode  # noqa: E402
from omegaconf import DictConfig, OmegaConf  # noqa: E402

from bench.command_line import CommandLine  # noqa: E402
from bench.config_check import check_command_line  # noqa: E402
from bench.config_schema import register_schemas  # noqa: E402
from bench.deferred_interrupt import deferred_interrupt  # noqa: E402
from bench.parent_watch import announce_parent, parent_gone, stop_when_parent_dies  # noqa: E402
from bench.project_files import CONF_DIR  # noqa: E402
from bench.stop_signals import exit_status, install_stop_handlers, last_stop_signal, signal_name  # noqa: E402
from bench.sweep_accounting import account_for_interrupted_runs, current_sweep  # noqa: E402
from methods.errors import ConfigError  # noqa: E402

EXIT_BAD_INPUT = 2
EXIT_TRIAL_FAILED_ON_HARDWARE = 1
#: The shell's status for a process ended by SIGINT (128 + 2); SIGTERM gives 143 (128 + 15).
EXIT_INTERRUPTED = 130


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
def run(cfg: DictConfig) -> float | list[float]:
    """Hydra task: one trial into Hydra's run directory; returns max |l - l0| [m] (for sweepers).

    In a tuning study (``tuning`` set, ``-m``) the job runs its parameter set on every tuning scenario
    and returns the study's objective instead (`bench.tuning.tuning_job`).
    """
    from bench.run_trial import run_in_directory
    from bench.summary import format_summary
    from methods.stdout_line import print_line

    install_stop_handlers()  # also in a launcher's worker process: SIGINT and SIGTERM stop the trial
    hc = HydraConfig.get()
    if hc.mode == RunMode.MULTIRUN:
        stop_when_parent_dies(Path(hc.runtime.output_dir), Path(hc.sweep.dir))
    if cfg.get("tuning") is not None and hc.mode == RunMode.MULTIRUN:  # a tuning study's trial (bench/tuning)
        from bench.tuning.tuning_job import run_tuning_job

        return run_tuning_job(cfg)
    container = OmegaConf.to_container(cfg, resolve=True)
    if cfg.sim.name == "hardware" and (cfg.get("hardware") or {}).get("check", False):
        sys.exit(_check_hardware(container))
    run_dir = Path(hc.runtime.output_dir)
    choices = dict(hc.runtime.choices)
    outcome = run_in_directory(container, run_dir, progress=bool(cfg.progress) and hc.mode != RunMode.MULTIRUN)
    metrics = outcome.metrics
    if hc.mode == RunMode.MULTIRUN:
        from bench.results_table import append_trial_row
        from bench.trial_row import trial_row

        with deferred_interrupt() as held:  # the row is written whole, even on a second Ctrl-C
            append_trial_row(Path(hc.sweep.dir), trial_row(container, choices, metrics, run_dir), gather=False)
        if held.received:
            raise KeyboardInterrupt
    else:  # a sweep prints one line per trial and a table at the end instead (bench/sweep_callback.py)
        sync = "" if cfg.method.name == "mpc" else f" / {choices.get('sync')}"  # SLQ MPC has no sync policy
        title = f"{choices.get('method')}{sync} / {choices.get('sim')} on {choices.get('scenario')}"
        leader = None if cfg.method.name == "mpc" else str(cfg.leader)
        print_line(format_summary(metrics, f"{title}, seed {cfg.seed}  ->  {run_dir}", leader))  # `| head`: no crash
    if outcome.interrupted:
        stop = f"; safe stop: {metrics['safe_stop']}" if metrics.get("safe_stop") else ""
        print(f"error: trial interrupted ({signal_name(last_stop_signal())}) after {metrics.get('steps', 0)} "
              f"steps{stop}; its outputs are in {run_dir}", file=sys.stderr)
        if parent_gone():  # a worker of a sweep whose process was killed: nobody waits for its result
            sys.stderr.flush()
            os._exit(exit_status())
        sys.exit(exit_status())  # 130 (Ctrl-C) or 143 (SIGTERM); a sweep stops here too
    if cfg.sim.name == "hardware" and not metrics.get("reached_goal"):
        print(f"error: hardware trial ended: {metrics.get('failure')}", file=sys.stderr)
        if hc.mode != RunMode.MULTIRUN:
            sys.exit(EXIT_TRIAL_FAILED_ON_HARDWARE)
    value = metrics.get("load_length_error_max_m")
    return float(value) if isinstance(value, int | float) else float("inf")


def _before_workers() -> None:
    """In a warm launcher's process, before it forks its workers: what every job needs, loaded once.

    The trial's modules, the row writer's and the run's provenance (git and package versions,
    cached) are inherited by each forked worker instead of loaded by each at its first trial
    (`hydra_plugins.lf_bench_launcher`). pandas is not among them: no job needs it (`_while_workers`).
    """
    import pyarrow.parquet  # noqa: F401 - the time series' writer

    import bench.mcap_trial_sink  # noqa: F401
    import bench.results_table  # noqa: F401
    import bench.run_trial  # noqa: F401
    import bench.trial_row  # noqa: F401
    import methods.control.leader_follower_controller  # noqa: F401
    import methods.control.whole_body_mpc_controller  # noqa: F401
    from bench.provenance import provenance

    provenance()


def _while_workers() -> None:
    """In a warm launcher's process, in a thread while its workers run the jobs: the sweep's end's imports.

    The end gathers the rows into ``results.parquet`` and ``results.csv`` and prints the table
    (`bench.sweep_callback`): pandas and the report's grouping, which would otherwise
    follow the last trial.
    """
    import pandas.io.formats.csvs  # noqa: F401 - the end's writers
    import pandas.io.parquet  # noqa: F401
    import pyarrow.pandas_compat  # noqa: F401

    import bench.report.tables  # noqa: F401 - the end's table
    import bench.run_dir_row  # noqa: F401 - the end's reading of the rows
    import bench.sweep_callback  # noqa: F401


run.__wrapped__.before_workers = _before_workers  # read by the warm launcher (hydra/launcher=warm)
run.__wrapped__.while_workers = _while_workers


def _check_hardware(cfg: dict) -> int:
    """``hardware.check=true``: ping every device, print what answered, exit 0 only if all are well."""
    from bench.trial_builder import robot_limits
    from hardware import check_devices, format_reports

    reports = check_devices(cfg["hardware"], robot_limits(cfg["robot"]))
    print(format_reports(reports))
    return 0 if reports and all(r.ok for r in reports) else EXIT_TRIAL_FAILED_ON_HARDWARE


def main() -> None:
    """Check the command line's config first (one line, exit 2 on bad input), then hand over to Hydra.

    A run or a sweep is composed by one Hydra, with a loader that merges each defaults list once
    (`bench.config_loader`): the check's compositions are the run's. Help, ``--cfg``, ``--info``,
    shell completion and ``--experimental-rerun`` go through Hydra's own ``@hydra.main`` unchanged.
    """
    argv = sys.argv[1:]
    try:
        command_line = CommandLine.parse(argv)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
    # Hydra's argument parser takes its flags (-m, --config-dir) only before the overrides
    sys.argv[1:] = command_line.argv_for_hydra()
    register_schemas()
    from hydra._internal.utils import get_args_parser

    args = get_args_parser().parse_args(sys.argv[1:])  # a flag Hydra does not know: its usage line, exit 2
    if command_line.info or args.experimental_rerun is not None or (args.run and args.multirun):
        run()
        return
    hydra_app = _main_hydra(args)
    from bench.provenance import provenance

    # the provenance (git in two child processes, package versions) is looked up beside the check's
    # compositions, and waited for before Hydra runs anything: no thread of ours runs during the run
    early = threading.Thread(target=provenance, name="bench-provenance", daemon=True)
    early.start()
    try:
        warnings = check_command_line(argv, reuse_hydra=True)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
    early.join()
    for warning in warnings:
        print(f"warning: {warning}", file=sys.stderr)
    announce_parent()
    install_stop_handlers()
    try:
        _run_app(hydra_app, args)
    except KeyboardInterrupt:  # before or after a trial's control loop (the loop keeps its own record)
        name = signal_name(last_stop_signal())
        sweep = current_sweep()
        if sweep is not None:  # a launcher may have killed its workers before their trials wrote anything
            reason = f"interrupted ({name}) before the trial wrote its outputs"
            with deferred_interrupt():
                recorded = account_for_interrupted_runs(sweep, reason)
            if recorded:
                print(f"[sweep] {len(recorded)} interrupted trial(s) recorded as failed rows in {sweep}",
                      file=sys.stderr)
        print(f"error: interrupted ({name})", file=sys.stderr)
        sys.exit(exit_status())
    finally:
        from hydra.core.global_hydra import GlobalHydra

        GlobalHydra.instance().clear()


def _main_hydra(args: object) -> object:
    """The Hydra that ``@hydra.main`` would create for ``args``, composing with `ComposeOnceConfigLoader`.

    Its search path is built by Hydra's own functions, as ``hydra.main`` builds it (the primary
    config's folder, search-path plugins, ``--config-dir`` before the structured schemas).
    """
    from hydra._internal.hydra import Hydra
    from hydra._internal.utils import (
        create_automatic_config_search_path,
        detect_calling_file_or_module_from_task_function,
        detect_task_name,
    )
    from hydra.core.config_search_path import SearchPathQuery
    from hydra.core.global_hydra import GlobalHydra

    from bench.config_loader import ComposeOnceConfigLoader

    calling_file, calling_module = detect_calling_file_or_module_from_task_function(run)
    config_path = args.config_path if args.config_path is not None else str(CONF_DIR)
    search_path = create_automatic_config_search_path(calling_file, calling_module, config_path)
    if args.config_dir is not None:  # checked by CommandLine.parse: a folder
        search_path.prepend(provider="command-line", path=f"file://{os.path.abspath(args.config_dir)}",
                            anchor=SearchPathQuery(provider="schema"))
    hydra_app = Hydra(task_name=detect_task_name(calling_file, calling_module),
                      config_loader=ComposeOnceConfigLoader(config_search_path=search_path))
    GlobalHydra.instance().clear()
    GlobalHydra.instance().initialize(hydra_app)
    return hydra_app


def _run_app(hydra_app: object, args: object) -> None:
    """Run or sweep as Hydra's ``_run_hydra`` does, with the task function `run` wraps."""
    from hydra._internal import utils as hydra_utils

    config_name = args.config_name if args.config_name is not None else "config"
    overrides = list(args.overrides)
    mode = hydra_app.get_mode(config_name=config_name, overrides=overrides)  # from the loader's merged config
    hydra_utils._run_app(run=not args.multirun, multirun=args.multirun, mode=mode, hydra=hydra_app,
                         config_name=config_name, task_function=run.__wrapped__, overrides=overrides)


def exit_at_once(status: int = 0) -> None:
    """End the process as Python's own exit would, without freeing every object first (slow after a sweep).

    Python's exit runs the atexit handlers (a launcher's workers joined, logging flushed), flushes
    the standard streams, then tears down every module and object, which nothing here needs. Where
    another thread still runs (joblib's or Ray's, whose exit hooks Python runs before the atexit
    handlers), or a profiler or tracer watches (``python -m cProfile``, coverage: they write their
    data after the module returns), the exit is Python's own.
    """
    import atexit

    if threading.active_count() > 1 or sys.getprofile() is not None or sys.gettrace() is not None:
        sys.exit(status)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, AttributeError, ValueError):  # a closed pipe (| head), no stream, a closed file
            if stream is sys.stdout:
                status = status or 120  # what Python's own exit gives when stdout cannot be flushed
    os._exit(status)


if __name__ == "__main__":
    main()
    exit_at_once(0)
