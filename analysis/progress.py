# SPDX-License-Identifier: GPL-2.0-or-later
# Copyright (C) 2026 the sawtooth authors; see LICENSE
"""A small progress bar for long batches (no third-party packages): points done, failures, running,
elapsed time and an estimate of the time remaining, on stderr.

On a terminal the bar is redrawn in place (at most a few times a second); otherwise (a pipe, a log
file, a test) one line is printed each time a point finishes or fails, so logs stay readable."""

import sys
import time


def format_duration(seconds) -> str:
    """H:MM:SS (or M:SS below an hour); '--:--' when unknown."""
    if seconds is None or seconds != seconds or seconds < 0:
        return "--:--"
    seconds = int(round(seconds))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """Progress(total, done=0, failed=0): update(done, failed, running) as work proceeds, then
    close(). done/failed count every finished point, including those finished by an earlier run
    (given at construction); the estimate only uses the points finished in this session."""

    def __init__(
        self,
        total,
        done=0,
        failed=0,
        stream=None,
        label="sweep",
        width=28,
        enabled=True,
        tty=None,
        clock=time.monotonic,
    ):
        self.total = total
        self.stream = stream if stream is not None else sys.stderr
        self.label = label
        self.width = width
        self.enabled = enabled
        self.tty = self.stream.isatty() if tty is None else tty
        self.clock = clock
        self.start = clock()
        self.initial = done + failed
        self.done, self.failed, self.running = done, failed, 0
        self._last_draw = 0.0
        self._last_counts = None
        self._drawn = False

    def eta(self):
        """Seconds remaining, from the rate of points finished in this session (None if unknown)."""
        finished_now = self.done + self.failed - self.initial
        left = self.total - self.done - self.failed
        if left <= 0:
            return 0.0
        if finished_now <= 0:
            return None
        return (self.clock() - self.start) / finished_now * left

    def line(self) -> str:
        finished = self.done + self.failed
        frac = finished / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        bar = "#" * fill + "." * (self.width - fill)
        return (
            f"{self.label} [{bar}] {finished}/{self.total} "
            f"({self.done} ok, {self.failed} failed, {self.running} running) "
            f"elapsed {format_duration(self.clock() - self.start)}, "
            f"ETA {format_duration(self.eta())}"
        )

    def update(self, done=None, failed=None, running=None, force=False):
        if done is not None:
            self.done = done
        if failed is not None:
            self.failed = failed
        if running is not None:
            self.running = running
        if not self.enabled:
            return
        counts = (self.done, self.failed)
        now = self.clock()
        if self.tty:
            if force or counts != self._last_counts or now - self._last_draw > 0.25:
                self.stream.write("\r\x1b[2K" + self.line())
                self.stream.flush()
                self._drawn = True
                self._last_draw = now
        elif force or counts != self._last_counts:
            self.stream.write(self.line() + "\n")
            self.stream.flush()
        self._last_counts = counts

    def message(self, text):
        """A line of text that does not garble the bar."""
        if not self.enabled:
            return
        if self.tty and self._drawn:
            self.stream.write("\r\x1b[2K")
        self.stream.write(text + "\n")
        self.stream.flush()
        if self.tty and self._drawn:
            self.stream.write(self.line())
            self.stream.flush()

    def close(self):
        if not self.enabled:
            return
        if self.tty:
            self.stream.write("\r\x1b[2K" + self.line() + "\n")
            self.stream.flush()
        elif (self.done, self.failed) != self._last_counts:
            self.update(force=True)
