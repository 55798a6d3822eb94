"""One sweep case as a Dask task: ``sphwave run`` in a child process, its output in the log.

The task runs the case exactly as the command line does (``python -m sphwave_cli run CASE
--out DIR --set ... --threads N --quiet``, or ``--resume DIR`` when the folder holds an
unfinished run with a checkpoint), so a sweep case writes the same files, the same summary and
ends with the same exit code as ``sphwave run``; a crash or a kill of the run cannot take the
worker down. What it does around that:

* the case log (``run.log`` in the case folder) gets the child's stdout and stderr, one block
  per attempt with a header naming the sweep run, host, worker and command;
* the log is locked (``flock``) by the task and, through the inherited file, by the child: a
  retry of the case after its worker died waits until the orphaned run has written its final
  state, then resumes from it;
* the child dies with its worker (``PR_SET_PDEATHSIG``: SIGTERM, so it writes a final snapshot,
  checkpoint and summary first) and sits in a session of its own, so a Ctrl-C at the sweep's
  terminal reaches it only through the sweep's stop event: SIGINT, exit 130;
* the result (a dict) carries status, exit code, message, host, attempt, the summary and the
  case's scalar results (``sweep.results``).

Dask is imported only inside the task, so the module is importable without it.
"""
from __future__ import annotations

import ctypes
import fcntl
import os
import signal
import socket
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from sphwave_cli.output.run_folder import read_summary
from sphwave_cli.sweep.plan import DONE, FAILED, LOG_NAME, RESUME, folder_state

POLL_S = 0.5               # how often a task looks at its child and the stop event
LOCK_WAIT_S = 600.0        # longest wait for an earlier process of the case to let go
ATTEMPT_MARK = "=== sphwave sweep"
EXIT_STATUS = {0: "finished", 3: "failed", 130: "interrupted", 143: "interrupted"}

_PR_SET_PDEATHSIG = 1
try:
    _prctl = ctypes.CDLL(None, use_errno=True).prctl   # resolved before any fork
except (OSError, AttributeError):                      # not Linux: no parent-death signal
    _prctl = None


def _child_setup(parent_pid: int):
    def setup():
        if _prctl is not None:
            _prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
            if os.getppid() != parent_pid:   # the worker died between fork and prctl
                os._exit(143)
    return setup


def command(job: dict, state: str) -> list[str]:
    """The ``sphwave run`` command line of a case in its state."""
    py = [sys.executable, "-m", "sphwave_cli", "run"]
    tail = ["--threads", str(job["threads"]), "--quiet"]
    if state == RESUME:
        return py + ["--resume", job["folder"]] + tail
    sets = [a for kv in job["overrides"] for a in ("--set", kv)]
    return py + [job["base"], "--out", job["folder"], *sets, *tail, "--overwrite"]


def _lock(log, folder: Path, deadline: float) -> bool:
    announced = False
    while True:
        try:
            fcntl.flock(log.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            return True
        except BlockingIOError:
            if not announced:
                log.write(f"{ATTEMPT_MARK}: waiting for an earlier process of this case to "
                          "finish writing\n".encode())
                log.flush()
                announced = True
            if time.monotonic() > deadline:
                return False
            time.sleep(0.2)


def _worker_context(job):
    """(worker address, stop-requested function, announce function) inside a Dask worker;
    stand-ins outside one (the task called directly)."""
    try:
        from distributed import Event, get_worker

        worker = get_worker()
    except (ImportError, ValueError):
        return "", (lambda: False), (lambda msg: None)
    stop = Event(job["stop_event"]) if job.get("stop_event") else None
    topic = job.get("topic")

    def stopped():
        try:
            return stop is not None and stop.is_set()
        except Exception:  # the scheduler went away: nobody is waiting for this case
            return False

    def announce(msg):
        if topic:
            worker.log_event(topic, msg)
    return worker.address, stopped, announce


def _last_error(log_path: Path, offset: int) -> str:
    """The last ``sphwave: error`` (or internal error) line the run wrote after ``offset``."""
    try:
        with open(log_path, "rb") as f:
            f.seek(offset)
            lines = f.read().decode(errors="replace").splitlines()
    except OSError:
        return ""
    msgs = [ln.removeprefix("sphwave: ").removeprefix("error: ") for ln in lines
            if ln.startswith(("sphwave: error:", "sphwave: internal error", "sphwave: interrupted"))]
    return msgs[0] if msgs else (lines[-1] if lines else "")


def run_case_task(job: dict) -> dict:
    """Run one case (``job``: folder, base, overrides, threads, run_id, stop_event, topic,
    retry_failed); returns its record. Never raises for a failed run: the record says why."""
    started = time.monotonic()
    folder = Path(job["folder"])
    host = socket.gethostname()
    worker, stopped, announce = _worker_context(job)
    record = {"name": job["name"], "host": host, "worker": worker, "pid": os.getpid(),
              "status": "pending", "exit_code": None, "message": "", "attempt": 0}
    folder.mkdir(parents=True, exist_ok=True)
    log_path = folder / LOG_NAME
    with open(log_path, "ab", buffering=0) as log:
        if not _lock(log, folder, time.monotonic() + LOCK_WAIT_S):
            record.update(status="failed", message=f"{log_path}: still locked by another "
                          f"process after {LOCK_WAIT_S:.0f} s")
            return record
        if stopped():
            return record          # the sweep is stopping: not started
        state = folder_state(folder)
        if state == DONE or (state == FAILED and not job.get("retry_failed")):
            return _finish(record, folder, "finished" if state == DONE else "failed", None,
                           started, ran=False)
        if state == FAILED:
            state = "start"
        attempt = 1 + sum(1 for ln in log_path.read_text(errors="replace").splitlines()
                          if ln.startswith(f"{ATTEMPT_MARK} {job['run_id']} attempt"))
        cmd = command(job, state)
        stamp = datetime.now(timezone.utc).isoformat(timespec="seconds")
        log.write(f"{ATTEMPT_MARK} {job['run_id']} attempt {attempt}: {host} pid {os.getpid()} "
                  f"worker {worker or '-'} at {stamp}: {' '.join(cmd)}\n".encode())
        offset = log.tell()
        env = dict(os.environ, NUMBA_NUM_THREADS=str(job["threads"]), PYTHONUNBUFFERED="1")
        record["attempt"] = attempt
        announce({"event": "started", "name": job["name"], "host": host, "worker": worker,
                  "attempt": attempt, "time": time.time()})
        proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                env=env, start_new_session=True,
                                preexec_fn=_child_setup(os.getpid()))
        interrupted = False
        while True:
            try:
                code = proc.wait(timeout=POLL_S)
                break
            except subprocess.TimeoutExpired:
                if not interrupted and stopped():
                    proc.send_signal(signal.SIGINT)   # stop after this step, write final state
                    interrupted = True
        status = EXIT_STATUS.get(code, "failed")
        message = "" if code == 0 else _last_error(log_path, offset)
        if interrupted and code != 0 and (read_summary(folder) or {}).get("status") == "finished":
            # the stop reached the run after it had written its final state (as it exited)
            status, message = "finished", ""
        if status == "interrupted" and not interrupted:
            status = "failed"
            message = (f"stopped by {'SIGINT' if code == 130 else 'SIGTERM'} from outside the "
                       f"sweep ({message})")
        if code not in EXIT_STATUS:
            message = f"exit code {code}: {message}" if code >= 0 else \
                f"killed by {signal.Signals(-code).name}"
        log.write(f"{ATTEMPT_MARK} {job['run_id']} attempt {attempt} ended: exit {code} "
                  f"({status}) after {time.monotonic() - started:.1f} s\n".encode())
        return _finish(record, folder, status, code, started, message=message)


def _finish(record, folder, status, code, started, message="", ran=True):
    from sphwave_cli.sweep.results import case_results

    summary = read_summary(folder)
    if not message and summary and status == "failed":
        message = summary.get("message") or ""
    try:
        results = case_results(folder)
    except Exception as exc:  # a result we cannot compute must not lose the run's record
        results = {}
        message = message or f"results: {type(exc).__name__}: {exc}"
    record.update(status=status, exit_code=code, message=message, summary=summary,
                  results=results, ran=ran, task_wall_s=time.monotonic() - started)
    return record
