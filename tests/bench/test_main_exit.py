"""`bench.__main__.exit_at_once`: Python's exit without the teardown, its handlers and output kept."""

import subprocess
import sys

import pytest

pytestmark = pytest.mark.integration


def _python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)


def test_the_exit_runs_the_atexit_handlers_and_flushes_the_streams_but_frees_nothing():
    code = (
        "import atexit, sys\n"
        "from bench.__main__ import exit_at_once\n"
        "class Kept:\n"
        "    def __del__(self):\n"
        "        print('torn down', flush=True)\n"
        "kept = Kept()\n"
        "atexit.register(lambda: print('handler ran', flush=True))\n"
        "sys.stdout.write('no newline yet')\n"
        "sys.stderr.write('to stderr')\n"
        "exit_at_once(0)\n"
        "print('not reached')\n"
    )
    proc = _python(code)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "no newline yethandler ran\n" and proc.stderr == "to stderr"


@pytest.mark.parametrize("daemon", [False, True])
def test_a_running_thread_gets_pythons_own_exit(daemon):
    """A thread's own exit hooks (joblib's executor, concurrent.futures) run before the atexit handlers."""
    code = (
        "import threading, time\n"
        "from bench.__main__ import exit_at_once\n"
        "threading._register_atexit(lambda: print('thread hook ran', flush=True))\n"
        "def late():\n"
        "    time.sleep(0.3)\n"
        f"threading.Thread(target=late, daemon={daemon}).start()\n"
        "exit_at_once(3)\n"
    )
    proc = _python(code)
    assert proc.returncode == 3, proc.stderr
    assert proc.stdout == "thread hook ran\n"


def test_a_profiled_run_keeps_its_profile(tmp_path):
    """``python -m cProfile -o FILE`` writes FILE after the module returns: the exit waits for it."""
    script = tmp_path / "script.py"
    script.write_text("from bench.__main__ import exit_at_once\nexit_at_once(0)\n")
    out = tmp_path / "run.prof"
    proc = subprocess.run([sys.executable, "-m", "cProfile", "-o", str(out), str(script)], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert out.is_file() and out.stat().st_size > 0
