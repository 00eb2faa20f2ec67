"""The trial log's cost over the default kinematic trial's 456 steps, against the way it was written before.

The reference, measured in the same run, is the sink's per-step work as it was at bf47136: each message
built as a dict (`bench.mcap_messages`), `json.dumps`, the `mcap` library's `Writer`, 16 KiB zstd chunks,
flushed as often. Rounds alternate; the ratio (reference / today) is printed and kept in ``extra_info``.
Nothing about time is asserted: the test holds only that both write the same per-step messages.
"""

import json
import statistics
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer
from omegaconf import OmegaConf

from bench.arm_link_chain import ArmLinkChain
from bench.config_check import compose_config
from bench.mcap_messages import ros_time, scene_update, to_ns
from bench.mcap_trial_sink import McapTrialSink
from bench.trial import Trial

_BENCH_TESTS = str(Path(__file__).resolve().parents[1] / "bench")
if _BENCH_TESTS not in sys.path:  # the reference message builders sit in tests/bench
    sys.path.insert(0, _BENCH_TESTS)
from mcap_reference_messages import (  # noqa: E402
    commands_message,
    moving_transforms,
    rod_entity,
    state_message,
    step_metrics_message,
)

STEP_TOPICS = ("/tf", "/scene/rod", "/commands", "/state", "/metrics/step")


class _Recorder:
    def __init__(self):
        self.start_args, self.records = None, []

    def start(self, config, trajectories):
        self.start_args = (config, trajectories)

    def step(self, record):
        self.records.append(record)

    def event(self, *args):
        pass

    def finish(self, metrics):
        pass


@pytest.fixture(scope="module")
def default_trial():
    recorder = _Recorder()
    Trial(OmegaConf.to_container(compose_config(["sim=kinematic"]), resolve=True)).run([recorder])
    return recorder


def _today(path, trial):
    sink = McapTrialSink(path)
    sink.start(*trial.start_args)
    for record in trial.records:
        sink.step(record)
    sink.finish({})


def _reference(path, trial):
    """The per-step messages as bf47136 wrote them: dicts, json.dumps, the library writer."""
    chain = ArmLinkChain()
    with open(path, "wb") as f:
        writer = Writer(f, chunk_size=16 * 1024, compression=CompressionType.ZSTD)
        writer.start(profile="", library="lf-transport-bench")
        channels = {topic: writer.register_channel(topic, "json", 0) for topic in STEP_TOPICS}
        last_flush = 0
        for record in trial.records:
            ns = to_ns(record.time_s)
            stamp = ros_time(ns)
            messages = [("/tf", m) for m in moving_transforms(record, stamp, chain)]
            messages += [("/scene/rod", scene_update([rod_entity(record, stamp)])),
                         ("/commands", commands_message(record, stamp)), ("/state", state_message(record, stamp)),
                         ("/metrics/step", step_metrics_message(record, stamp))]
            for topic, message in messages:
                data = json.dumps(message, separators=(",", ":"), allow_nan=False).encode()
                writer.add_message(channels[topic], ns, data, ns)
            if ns - last_flush >= 0.5e9:
                writer.flush()
                last_flush = ns
        writer.finish()


def _step_messages(path, skip_tf=0):
    """The per-step topics' messages in file order, less the first ``skip_tf`` on /tf (the fixed links)."""
    with open(path, "rb") as f:
        messages = [(c.topic, m.data) for _, c, m in make_reader(f).iter_messages(log_time_order=False)
                    if c.topic in STEP_TOPICS]
    fixed = [i for i, m in enumerate(messages) if m[0] == "/tf"][:skip_tf]
    return [m for i, m in enumerate(messages) if i not in set(fixed)]


def test_trial_log_of_the_default_trial(benchmark, default_trial, tmp_path):
    benchmark.pedantic(_today, args=(tmp_path / "trial.mcap", default_trial), rounds=5, iterations=1)
    benchmark.extra_info["steps"] = len(default_trial.records)


def test_trial_log_against_the_way_it_was_written_before(benchmark, default_trial, tmp_path, capsys):
    today, reference = tmp_path / "today.mcap", tmp_path / "reference.mcap"
    times: dict[str, list[float]] = {"today": [], "reference": []}

    def alternate():
        for name, write, path in (("reference", _reference, reference), ("today", _today, today)):
            tic = time.perf_counter()
            write(path, default_trial)
            times[name].append(time.perf_counter() - tic)

    benchmark.pedantic(alternate, rounds=5, iterations=1)
    assert _step_messages(today, skip_tf=2 * len(ArmLinkChain().fixed)) == _step_messages(reference)
    ratio = statistics.median(times["reference"]) / statistics.median(times["today"])
    benchmark.extra_info |= {f"{k}_median_s": statistics.median(v) for k, v in times.items()} | {"ratio": ratio}
    with capsys.disabled():
        print(f"\ntrial log, {len(default_trial.records)} steps: today {statistics.median(times['today']) * 1e3:.1f} ms"
              f" (whole sink), before {statistics.median(times['reference']) * 1e3:.1f} ms (per-step part only):"
              f" {ratio:.2f}x")
