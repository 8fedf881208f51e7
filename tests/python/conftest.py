"""Fixtures of the Python suite: the package from the build tree (PYTHONPATH),
the CLI binary to compare with, and the corpus in ../shared (skipped when
absent)."""

import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _shared():
    env = os.environ.get("DELMESH_SHARED")
    p = pathlib.Path(env) if env else ROOT.parent / "shared"
    return p if (p / "meshes").is_dir() else None


@pytest.fixture(scope="session")
def meshes():
    s = _shared()
    if s is None:
        pytest.skip("../shared/meshes absent")
    return s / "meshes"


@pytest.fixture(scope="session")
def cli():
    """The delmesh binary: $DELMESH_CLI, else build/app/delmesh."""
    p = os.environ.get("DELMESH_CLI") or str(ROOT / "build" / "app" / "delmesh")
    if not os.access(p, os.X_OK):
        p = shutil.which("delmesh")
    if not p:
        pytest.skip("no delmesh binary (set DELMESH_CLI)")

    def run(*args, check=True):
        r = subprocess.run([p, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"delmesh {' '.join(map(str, args))}: {r.returncode}\n{r.stderr}")
        return r

    return run


def interrupted_run(call):
    """Runs `call` once to time it (`full`), then again with Ctrl-C a quarter
    into it; the second run must raise KeyboardInterrupt. Returns (elapsed,
    full): without a check inside the call, the KeyboardInterrupt would come
    when it returns, after about `full`."""
    import _thread
    import threading
    import time

    start = time.perf_counter()
    call()
    full = time.perf_counter() - start
    timer = threading.Timer(0.25 * full, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    return time.perf_counter() - start, full
