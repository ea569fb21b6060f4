r"""Progress reports of long commands: share done, real-time factor and time left.

On a terminal a run's report rewrites one line (``\r``); anywhere else (a log file, a CI
job, a pipe) it prints plain lines, one per tenth of the run or every
:data:`LINE_PERIOD` seconds, so nothing piles into one line and nothing is silent for long.
Pure Python: the command line imports it before numpy.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO

LINE_PERIOD = 30.0
"""Wall time [s] after which a plain-line report prints again, whatever the share done."""


def format_duration(seconds: float) -> str:
    """Return ``seconds`` [s] as ``12 s``, ``3:05`` (min:s) or ``1:02:03`` (h:min:s)."""
    if seconds != seconds or seconds == float("inf"):
        return "?"
    whole = round(seconds)
    if whole < 60:
        return f"{whole} s"
    minutes, secs = divmod(whole, 60)
    if minutes < 60:
        return f"{minutes}:{secs:02d}"
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"


class RunProgress:
    """Report a simulation's progress: share done, simulated time, real-time factor, time left.

    ``simulating ...  48 % (2.9 / 6 s simulated, 0.41× real time, 7 s left)``.

    Call it with the share done in [0, 1] (it is an experiment's ``progress`` callback,
    :class:`footfall.scenarios.experiment.RunOptions`), then :meth:`done`.

    Parameters
    ----------
    simulated
        The run's simulated time [s], for the real-time factor (simulated per wall second).
    stream
        Where to write (default: standard output).
    terminal
        Rewrite one line; default: whether ``stream`` is a terminal.
    clock
        Wall clock [s] (tests pass their own).
    action
        What it reports on (``rendering video`` for a video drawn from a run's log).
    """

    def __init__(
        self,
        simulated: float,
        stream: TextIO | None = None,
        terminal: bool | None = None,
        clock: Callable[[], float] = time.perf_counter,
        action: str = "simulating",
    ) -> None:
        self.simulated = simulated
        self.action = action
        self.stream = stream or sys.stdout
        self.terminal = self.stream.isatty() if terminal is None else terminal
        self._clock = clock
        self._start = clock()
        self._last_line = self._start
        self._last_tenth = 0

    def _text(self, fraction: float) -> str:
        elapsed = self._clock() - self._start
        text = f"  {self.action} ... {100 * fraction:3.0f} %"
        if fraction <= 0.0 or elapsed <= 0.0:
            return text
        factor = fraction * self.simulated / elapsed
        left = elapsed * (1.0 - fraction) / fraction
        return (
            f"{text} ({fraction * self.simulated:.3g} / {self.simulated:.3g} s simulated, "
            f"{factor:.2g}× real time, {format_duration(left)} left)"
        )

    def __call__(self, fraction: float) -> None:
        """Report the share done, ``fraction`` in [0, 1]."""
        if self.terminal:
            self.stream.write(f"\r{self._text(fraction)}\033[K")
            self.stream.flush()
            return
        now, tenth = self._clock(), int(10 * fraction)
        if tenth > self._last_tenth or now - self._last_line >= LINE_PERIOD:
            self._last_tenth, self._last_line = tenth, now
            print(self._text(fraction), file=self.stream, flush=True)

    def done(self) -> None:
        """Report the end: wall time and real-time factor."""
        elapsed = self._clock() - self._start
        factor = f", {self.simulated / elapsed:.2g}× real time" if elapsed > 0.0 else ""
        end = "\r" if self.terminal else ""
        clear = "\033[K" if self.terminal else ""
        print(
            f"{end}  {self.action} ... done in {format_duration(elapsed)}{factor}{clear}",
            file=self.stream,
            flush=True,
        )


class TrialProgress:
    """Count finished trials of a batch (bisections, sweep cases): elapsed and time left.

    ``report(text)`` prints ``  [3/12] text (1:02 elapsed, 3:06 left)``, one plain line each.
    """

    def __init__(
        self,
        total: int,
        stream: TextIO | None = None,
        clock: Callable[[], float] = time.perf_counter,
    ) -> None:
        self.total = total
        self.finished = 0
        self.stream = stream or sys.stdout
        self._clock = clock
        self._start = clock()

    def report(self, text: str) -> None:
        """Count one more finished trial and print it with the time taken and left."""
        self.finished += 1
        elapsed = self._clock() - self._start
        left = elapsed * (self.total - self.finished) / self.finished
        width = len(str(self.total))
        print(
            f"  [{self.finished:{width}d}/{self.total}] {text} ({format_duration(elapsed)} "
            f"elapsed, {format_duration(max(left, 0.0))} left)",
            file=self.stream,
            flush=True,
        )
