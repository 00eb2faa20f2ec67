"""The ``hydra/launcher=warm`` choice: its settings, registered in Hydra's ConfigStore.

Hydra imports this module when it scans ``hydra_plugins`` for plugins; it stays light (no pool,
no worker) so that scan costs nothing on a plain run.
"""

from dataclasses import dataclass

from hydra.core.config_store import ConfigStore


@dataclass
class WarmLauncherConf:
    """``hydra/launcher=warm``: one process per core, each running many jobs.

    Attributes:
        n_jobs: Worker processes; -1 for one per usable core (``os.sched_getaffinity``). Never
            more than the batch has jobs.
        start_method: ``fork`` (workers inherit the sweep's imports and composed configs: the
            fastest, Linux), ``forkserver`` or ``spawn`` (macOS, Windows: workers import once each);
            ``auto`` takes ``fork`` where the platform offers it, else ``spawn``.
        stop_grace_s: After Ctrl-C or SIGTERM of the sweep, how long the workers may take to stop
            their trials and write their outputs before they are killed [s].
    """

    _target_: str = "hydra_plugins.lf_bench_launcher.warm_launcher.WarmLauncher"
    n_jobs: int = -1
    start_method: str = "auto"
    stop_grace_s: float = 15.0


ConfigStore.instance().store(group="hydra/launcher", name="warm", node=WarmLauncherConf,
                             provider="lf_bench_launcher")
