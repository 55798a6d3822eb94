"""Shared test helpers: the repository root, a CLI runner, small lattices."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"
SHARED = ROOT.parent / "shared"

# pytest-xdist runs the tests in several worker processes (pyproject.toml's addopts). Numba's
# cache is not safe to fill from two processes at once (parallel=True functions can load
# another process's half-made entry and crash: numba issue #4807), so each worker, and the CLI
# runs it starts, compiles into a cache folder of its own: under NUMBA_CACHE_DIR when that is
# set, else under sphwave's default (sphwave_cli/_numba_cache.py, which then adds the source
# tag; it also updates numba's live configuration should numba have been imported first).
# The workers share the cores: numba's OpenMP threads, which spin-wait between parallel
# regions, are told to sleep instead, so that one worker's idle threads do not take the core
# another worker compiles on (the variable is read when libgomp loads, at the first parallel
# call).
_WORKER = os.environ.get("PYTEST_XDIST_WORKER")
if _WORKER:
    _xdg = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    _base = Path(os.environ.get("NUMBA_CACHE_DIR") or Path(_xdg) / "sphwave" / "numba")
    os.environ["NUMBA_CACHE_DIR"] = str(_base / f"xdist-{_WORKER}")
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")


# Subcommands that only read and check a case (no time loop, no signal handlers, no threads):
# run in this process through click's runner, the same ``main`` a console script calls, so
# that the many bad-input tests do not each pay an interpreter start and the imports (about
# 3 s a call). Everything else runs as a real subprocess.
IN_PROCESS = {"check", "motion"}


def run_cli(*args, cwd=None, timeout=600):
    """Run ``python -m sphwave_cli ARGS``; returns a CompletedProcess (text): in this process
    for the read-only subcommands (``IN_PROCESS``), as a subprocess otherwise."""
    args = [str(a) for a in args]
    if args and args[0] in IN_PROCESS and cwd is None:
        return _run_in_process(args)
    env = dict(os.environ)
    return subprocess.run([sys.executable, "-m", "sphwave_cli", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout, env=env)


def _run_in_process(args):
    from click.testing import CliRunner

    from sphwave_cli.cli import main

    result = CliRunner().invoke(main, args, prog_name="sphwave")
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    return subprocess.CompletedProcess(["sphwave", *args], result.exit_code, result.stdout,
                                       result.stderr)


@pytest.fixture
def cli():
    return run_cli


def lattice(nx, ny, dx, x0=0.0, y0=0.0):
    """Square lattice of nx x ny points, spacing dx, centres dx/2 from (x0, y0)."""
    xs = x0 + (np.arange(nx) + 0.5) * dx
    ys = y0 + (np.arange(ny) + 0.5) * dx
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    return gx.ravel(), gy.ravel()


@pytest.fixture(scope="session")
def coarse_record():
    """The pinned coarse dam break (sphwave_cli/pinning.py), run once for the session: the state after
    its pinned steps, then gauges and energies at a few times (test_pins.py, test_physics.py)."""
    from sphwave_cli import pinning

    return pinning.record()
