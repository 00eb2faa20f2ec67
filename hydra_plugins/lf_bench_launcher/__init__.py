"""Warm-worker launcher for Hydra sweeps: ``hydra/launcher=warm`` (see `config.WarmLauncherConf`)."""

__all__: list[str] = []
