"""Keeping a controller safe and visible: stop requests, a link watchdog, progress lines.

:class:`StopRequest` turns SIGINT/SIGTERM into a flag, so that a node can
still publish its last command (rclpy's own handler would shut its context
down first). :class:`Watchdog` tells when a stream has been silent too long by
the steady clock; :class:`RateMeter` measures the real-time factor (simulated
seconds per wall second) over a window. All take times as arguments: no clocks
are read here, so the logic runs the same in tests.
"""

import math
import signal


class StopRequest:
    """Set by SIGINT or SIGTERM once :meth:`install` ran; ``signal_name`` says which."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.signal_name = None

    @property
    def requested(self):
        return self.signal_name is not None

    def install(self):
        for number in self.SIGNALS:
            signal.signal(number, self._handle)
        return self

    def _handle(self, number, frame):
        self.signal_name = signal.Signals(number).name


class Watchdog:
    """Expired when ``timeout`` s passed since the last :meth:`feed`; unarmed before the first."""

    def __init__(self, timeout):
        self.timeout = timeout
        self.last = math.nan

    def feed(self, now):
        """Note a message at ``now``; the silence it ends (s, NaN for the first)."""
        silence, self.last = now - self.last, now
        return silence

    def expired(self, now):
        return now - self.last > self.timeout     # False while last is NaN


class RateMeter:
    """Real-time factor between successive :meth:`measure` calls (NaN on the first)."""

    def __init__(self):
        self._last = None

    def measure(self, wall, sim_time):
        last, self._last = self._last, (wall, sim_time)
        if last is None or wall <= last[0]:
            return math.nan
        return (sim_time - last[1]) / (wall - last[0])
