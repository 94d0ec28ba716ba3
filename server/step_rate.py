"""Control steps per second over a sliding window of wall time."""

from __future__ import annotations

from collections import deque


class StepRate:
    """Steps per second measured over the last `window_s` seconds of samples."""

    def __init__(self, window_s: float = 2.0) -> None:
        self.window_s = window_s
        self._samples: deque[tuple[float, int]] = deque()

    def add(self, t: float, steps_done: int) -> None:
        """Record the step counter at wall time `t` (seconds, monotonic)."""
        self._samples.append((t, steps_done))
        # Keep one sample at or beyond the window edge so the rate spans the whole window.
        while len(self._samples) > 2 and t - self._samples[1][0] >= self.window_s:
            self._samples.popleft()

    def per_second(self) -> float:
        """The rate between the oldest and newest sample in the window; 0 before two samples."""
        if len(self._samples) < 2:
            return 0.0
        (t0, s0), (t1, s1) = self._samples[0], self._samples[-1]
        return max(0.0, (s1 - s0) / (t1 - t0)) if t1 > t0 else 0.0
