"""Full-state checkpoints for ``sphwave run --resume``: the simulation's arrays and clock plus
what the writers had collected (snapshot list, gauge rows), in one ``checkpoint.npz`` replaced
atomically. A resumed run takes the same steps as an uninterrupted one: same particles at the
same times, bit for bit. ``output.run_folder.read_checkpoint`` reads it back."""
from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from sphwave_cli.output.files import TimeInterval, write_atomic
from sphwave_cli.output.run_folder import CHECKPOINT


class CheckpointWriter:
    """Writes a checkpoint every ``interval`` of simulated time and when the run ends."""

    def __init__(self, out_dir, interval, snapshots=None, gauges=None, case_dir="."):
        self.path = Path(out_dir) / CHECKPOINT
        self.schedule = TimeInterval(interval)
        self.snapshots, self.gauges = snapshots, gauges
        self.case_dir = str(case_dir)

    def start(self, sim):
        self.schedule.advance(sim.t)

    def due(self, t):
        return self.schedule.due(t)

    def write(self, sim):
        save(self.path, sim, self.snapshots, self.gauges, self.case_dir)
        self.schedule.advance(sim.t)

    def finish(self, sim, status, message):
        save(self.path, sim, self.snapshots, self.gauges, self.case_dir)


def save(path, sim, snapshots, gauges, case_dir):
    meta = {"snapshots": snapshots.entries if snapshots else [],
            "gauges": gauges.rows if gauges else {}, "case_dir": case_dir}
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(json.dumps(meta)), **sim.state_dict())
    write_atomic(path, buf.getvalue())
