"""A non-editable install on a machine without a C++ compiler runs `python -m bench sim=kinematic` from an empty folder.

The checkout's tracked files are copied to a temporary folder (so no ``build/`` left by an earlier
build reaches the wheel), installed with ``pip install --no-deps --target`` with ``CC`` and ``CXX``
naming a missing program (``LF_BUILD_KERNEL`` unset: the build finds no compiler, so it neither
compiles nor asks for the header wheels; the dependencies are this environment's), and the trial is run with
only that folder on ``PYTHONPATH`` and the editable install's import hook removed, so every module
and data file comes from the installed copy.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Left out of the copy when the checkout is not a git repository.
NOT_SOURCES = shutil.ignore_patterns(".git", ".venv", "build", "outputs", "multirun", "*.egg-info", "__pycache__",
                                     "*.so", ".pytest_cache", ".hypothesis", ".benchmarks", ".ruff_cache", "results")

RUN = """
import runpy, sys
sys.meta_path[:] = [f for f in sys.meta_path if "__editable__" not in getattr(f, "__module__", "")]
import bench, methods, sims
from bench.project_files import CONF_DIR, FOXGLOVE_LAYOUT
print("FILES", bench.__file__, methods.__file__, sims.__file__, CONF_DIR, FOXGLOVE_LAYOUT)
sys.argv = ["bench", "sim=kinematic", "progress=false", "hydra.run.dir=" + sys.argv[1]]
runpy.run_module("bench", run_name="__main__")
"""


def copy_sources(dest: Path) -> None:
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=False)
    if listed.returncode != 0:
        shutil.copytree(ROOT, dest, ignore=NOT_SOURCES)
        return
    for name in listed.stdout.decode().split("\0"):
        if name and (ROOT / name).is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, dest / name)


@pytest.mark.integration
def test_a_wheel_built_without_a_compiler_runs_a_trial_from_an_empty_folder(tmp_path):
    src, site, empty = tmp_path / "src", tmp_path / "site", tmp_path / "empty"
    src.mkdir()
    empty.mkdir()
    copy_sources(src)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LF_SQP_KERNEL", "LF_BUILD_KERNEL")}
    missing = str(tmp_path / "no-such-compiler")
    install = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-v", "--no-deps", "--target", str(site), str(src)],
        env={**env, "CC": missing, "CXX": missing}, capture_output=True, text=True, timeout=600,
    )
    assert install.returncode == 0, install.stderr
    said = f"not building methods.ik._sqp_kernel (no compiler: CC is '{missing}', which is not found)"
    assert said in install.stdout + install.stderr
    assert (site / "bench" / "conf" / "config.yaml").is_file()
    assert (site / "bench" / "foxglove" / "layout.json").is_file()
    assert (site / "sims" / "assets" / "turtlebot3_waffle_pi_omx.urdf").is_file()
    assert sorted(p.name for p in (site / "bench" / "conf" / "local").iterdir()) == ["README.md"]
    assert not list(site.glob("methods/ik/_sqp_kernel*"))
    assert (site / "hydra_plugins" / "lf_bench_launcher" / "warm_launcher.py").is_file()  # hydra/launcher=warm
    assert not (site / "hydra_plugins" / "__init__.py").exists()  # a namespace, shared with Hydra's other plugins

    proc = subprocess.run(
        [sys.executable, "-c", RUN, str(empty / "run")], env={**env, "PYTHONPATH": str(site)}, cwd=empty,
        capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    files = next(line for line in proc.stdout.splitlines() if line.startswith("FILES")).split()[1:]
    assert all(Path(f).is_relative_to(site) for f in files), files
    assert "ik=proxsuite: SQP loop in Python (the compiled kernel is not built" in proc.stdout
    metrics = json.loads((empty / "run" / "metrics.json").read_text())
    assert metrics["reached_goal"] is True
    assert (empty / "run" / "trial.mcap").is_file()
    assert sorted(p.name for p in empty.iterdir()) == ["run"]
