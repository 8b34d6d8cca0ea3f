"""How much simulated time a wall-clock tick of the ``sim`` node may advance.

:class:`Pacer` keeps simulated time in step with the steady wall clock at a
real-time factor (simulated s per wall s): at each tick it gives the
simulated time the node should have reached. It is anchored at a (wall,
simulated) pair and re-anchored when the factor changes, after a pause, and
when the simulation lags more than ``max_lag`` wall seconds behind (so a
slow stretch is not followed by a burst: no spiral of death). Factor 0
means as fast as possible: no target, the node steps for a wall budget per
tick and then serves callbacks. Pure logic, no ROS.
"""

#: wall seconds a tick may spend stepping before it serves callbacks again
TICK_BUDGET = 0.02
#: wall seconds of lag after which the pacer gives up catching up
MAX_LAG = 0.25


class Pacer:
    """Target simulated time (ns) for a wall time (s), at a real-time factor."""

    def __init__(self, factor, wall, sim_ns, max_lag=MAX_LAG):
        self.max_lag = max_lag
        self.dropped_ns = 0
        self.restart(factor, wall, sim_ns)

    def restart(self, factor, wall, sim_ns):
        """Anchor at (wall s, simulated ns) with a new factor."""
        self.factor = factor
        self._wall = wall
        self._sim_ns = sim_ns

    def target_ns(self, wall, sim_ns):
        """Simulated ns to reach by ``wall``; None when running as fast as possible."""
        if self.factor == 0.0:
            return None
        target = self._sim_ns + int((wall - self._wall) * self.factor * 1e9)
        if target - sim_ns > self.max_lag * self.factor * 1e9:
            self.dropped_ns += target - sim_ns
            self.restart(self.factor, wall, sim_ns)
            return sim_ns
        return target
