"""What the autopilot knows of the ship: odometry as a navigation system reports it.

:class:`ShipSample` holds one odometry sample converted to the world (odom)
frame by :mod:`ramming_sim.conventions` (REP 103: twist in ``base_link``,
pitch about +y bow-down positive). :class:`SamplePairer` joins odometry and ice-force
samples by their stamps, so that each ship sample knows whether ice touched.
:func:`simulator_sample` is the same sample taken from a core
:class:`~ramming_sim.core.Simulator` in-process, without the messages.
"""

from collections import deque
from dataclasses import dataclass

from ..conventions import core_pitch, seconds


@dataclass(frozen=True)
class ShipSample:
    """One sample of the ship: stamp (s), CG x (m, from the initial ice edge), bow-up pitch.

    ``vx`` (m/s) is along the odom x axis; ``touching`` is True when the ice
    force on the ship is nonzero.
    """

    time: float
    x: float
    pitch_up: float
    vx: float
    touching: bool


def simulator_sample(sim):
    """The :class:`ShipSample` the sim node's ``odom`` and ``ice_force`` carry for ``sim`` now.

    Pitch and vx come back from REP 103 and ``base_link`` to the core's
    bow-up angle and world vx (:mod:`ramming_sim.conventions` inverts the node's), and
    ice touches when the ice force of the last advance is nonzero, as the
    autopilot node reads ``ice_force``.
    """
    x, _, pitch = sim.ship_pose
    force = sim.sample.contact + sim.sample.friction
    return ShipSample(sim.time, x, pitch, sim.ship_velocity[0],
                      bool(force[0] != 0.0 or force[1] != 0.0))


class SamplePairer:
    """Join odometry and ice-force samples of equal stamp, in stamp order.

    Feed :meth:`odom` with ``(stamp_ns, x, pitch, vx)`` and :meth:`ice` with
    ``(stamp_ns, touching)`` as they arrive, in any interleaving; each call
    returns the ship samples it completed. A sample whose partner never comes
    (a stamp older than the other stream's oldest) is dropped and counted.
    ``missed`` counts odometry stamps skipped between two received ones, in
    units of the smallest stamp step seen (the publish period).
    """

    def __init__(self):
        self._odom = deque()
        self._ice = deque()
        self.dropped = 0
        self.missed = 0
        self._last_ns = None
        self._period_ns = None

    def odom(self, ns, x, pitch, vx):
        if self._last_ns is not None and ns > self._last_ns:
            step = ns - self._last_ns
            self._period_ns = step if self._period_ns is None else min(self._period_ns, step)
            self.missed += round(step / self._period_ns) - 1
        self._last_ns = ns
        self._odom.append((ns, x, pitch, vx))
        return self._drain()

    def ice(self, ns, touching):
        self._ice.append((ns, touching))
        return self._drain()

    def _drain(self):
        done = []
        while self._odom and self._ice:
            odom_ns, ice_ns = self._odom[0][0], self._ice[0][0]
            if odom_ns < ice_ns:
                self._odom.popleft()
                self.dropped += 1
            elif ice_ns < odom_ns:
                self._ice.popleft()
                self.dropped += 1
            else:
                ns, x, pitch, vx = self._odom.popleft()
                done.append(ShipSample(seconds(ns), x, core_pitch(pitch), vx,
                                       self._ice.popleft()[1]))
        return done
