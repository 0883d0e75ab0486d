"""Advancing a 1D solver to a given time (shared by the grid and SPH solvers)."""

from __future__ import annotations


class TimeStepping:
    """``evolve`` for a solver with attributes ``t``, ``n_steps`` and methods ``max_dt()``, ``step(dt)``."""

    def evolve(self, t_end, max_steps=10_000_000, callback=None):
        """Advance to ``t_end`` exactly; ``callback(self)`` after every step."""
        if t_end < self.t:
            raise ValueError(f"t_end = {t_end!r} is before the current time {self.t!r}")
        while self.t < t_end and self.n_steps < max_steps:
            dt = min(self.max_dt(), t_end - self.t)
            if (t_end - self.t - dt) < 1e-12 * max(abs(t_end), 1.0):
                dt = t_end - self.t  # do not leave a round-off sliver for an extra step
            self.step(dt)
            if callback is not None:
                callback(self)
        return self
