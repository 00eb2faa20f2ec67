"""A Ctrl-C while a trial's outputs are completed waits for them, then ends the run."""

import os
import signal

import pytest

from bench.deferred_interrupt import deferred_interrupt


def test_sigint_inside_the_block_is_held_and_reported():
    with deferred_interrupt() as held:
        os.kill(os.getpid(), signal.SIGINT)
        done = True  # reached: the signal did not raise here
    assert done and held.received
    with pytest.raises(KeyboardInterrupt):  # outside, SIGINT is Ctrl-C again
        os.kill(os.getpid(), signal.SIGINT)


def test_no_sigint_no_report():
    with deferred_interrupt() as held:
        pass
    assert not held.received


def test_ctrl_c_while_the_outputs_are_written_waits_for_them(tmp_path, monkeypatch):
    from omegaconf import OmegaConf

    from bench import run_trial
    from bench.config_check import compose_config

    real = run_trial.write_outputs

    def interrupted_write(run_dir, outcome):
        os.kill(os.getpid(), signal.SIGINT)  # a second Ctrl-C just as the files are written
        real(run_dir, outcome)

    monkeypatch.setattr(run_trial, "write_outputs", interrupted_write)
    cfg = OmegaConf.to_container(
        compose_config(["sim=kinematic", "log_mcap=false", "max_duration_s=1"]), resolve=True
    )
    with pytest.raises(KeyboardInterrupt):
        run_trial.run_in_directory(cfg, tmp_path / "run")
    assert (tmp_path / "run" / "metrics.json").exists() and (tmp_path / "run" / "timeseries.parquet").exists()
    assert not list((tmp_path / "run").glob("*.tmp"))
