"""Progress line for long runs: simulated time / end time, dt, steps per second, ETA.

On a terminal the line is redrawn in place about once a second; in a log file (batch runs) a
new line is printed every ``log_seconds``. It checks the wall clock once per step, which costs
well under a microsecond against milliseconds of kernel work.

The rates (steps/s, particle-steps/s) and the ETA are measured from the end of the first step
on, not from the start: the first step compiles the kernels (seconds to minutes) and would make
the rate meaningless (the README's dam break once showed ``ETA 182:36:04`` at step 0). Until a
step has been timed after that one, the line shows ``--`` in their place.
"""
import sys
import time


def format_duration(seconds: float) -> str:
    if seconds != seconds or seconds == float("inf"):
        return "?"
    seconds = int(round(seconds))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class ProgressWriter:
    def __init__(self, end_time, stream=None, tty_seconds=1.0, log_seconds=10.0):
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.every = tty_seconds if self.tty else log_seconds
        self.end_time = end_time
        self._next = 0.0
        self._sim = None
        self._base = None  # (wall clock, sim time, steps) at the end of the first step

    def start(self, sim):
        self.t0 = time.perf_counter()
        self.t_sim0, self.steps0 = sim.t, sim.stats.steps
        self._next = self.t0 + self.every
        self._sim, self._base = sim, None

    def due(self, t):
        now = time.perf_counter()
        if self._base is None and self._sim is not None and self._sim.stats.steps > self.steps0:
            self._base = (now, self._sim.t, self._sim.stats.steps)
        return now >= self._next

    def rates(self, sim):
        """(steps/s, simulated s per wall s) since the end of the first step; None until a
        step after it has been timed."""
        if self._base is None:
            return None
        wall0, t_sim0, steps0 = self._base
        wall = time.perf_counter() - wall0
        steps = sim.stats.steps - steps0
        if steps <= 0 or not wall > 0.0 or not sim.t > t_sim0:
            return None
        return steps / wall, (sim.t - t_sim0) / wall

    def line(self, sim):
        steps = sim.stats.steps - self.steps0
        last_dt = sim.stats.dt_max if steps == 0 else (sim.t - self.t_sim0) / steps
        rates = self.rates(sim)
        if rates is None:
            speed, eta = "-- steps/s  -- M particle-steps/s", "--"
        else:
            rate, sim_rate = rates
            speed = f"{rate:,.0f} steps/s  {rate * sim.n / 1e6:.2f} M particle-steps/s"
            eta = format_duration(max(self.end_time - sim.t, 0.0) / sim_rate)
        return (f"t = {sim.t:.4f} / {self.end_time:g} s  ({100 * sim.t / self.end_time:5.1f} %)  "
                f"dt = {last_dt:.3g} s [{sim.dt_limit}]  {speed}  ETA {eta}")

    def write(self, sim):
        text = self.line(sim)
        if self.tty:
            self.stream.write("\r" + text + "\033[K")
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
        self._next = time.perf_counter() + self.every

    def finish(self, sim, status, message):
        if self.tty:
            self.stream.write("\r" + self.line(sim) + "\033[K\n")
            self.stream.flush()
