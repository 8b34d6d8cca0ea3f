"""Log times that never go back when the sim dies and a new one takes its place.

A recorder outlives the sim it records: after a kill, a new sim process
publishes the same topics, its simulated time restarting at 0. Its stamps
would go back in every channel of the bag, which readers take for a damaged
or unordered log. So the bag's time carries on: each sim is an *epoch*, and
the stamps of epoch n are logged at ``stamp + offset``, the offset placing
the new sim's time 0 ``seam`` (1 s) after the newest log time of the bag so
far. A channel enters the new epoch when its stamp goes back or its message
was published (DDS source timestamp) after the message that opened the
epoch; messages of the old sim arriving late keep their old offset.

:class:`SimEpochs` also tells the gaps of the time base (``odom``): more than
``gap`` (1 s) of the writer's wall clock between two messages, or a new sim.
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class Gap:
    """A silence of the time base: wall and log-time seconds, and whether a new sim ended it."""

    wall: float         # s, between the DDS source timestamps
    log: float          # s, between the log times
    new_sim: bool
    stamp: float        # s, the first stamp after the gap as the sim sent it

    def line(self):
        """The recorder's one warning line."""
        text = (f'no odom for {self.wall:.1f} s of wall time, {self.log:.2f} s of simulated '
                'time in the bag')
        if self.new_sim:
            text += (f': a new sim (its time restarted, at {self.stamp:.2f} s); the bag '
                     'logs it from 1 s after the last message on (docs/logs.md)')
        return text


class SimEpochs:
    """Map ``(topic, stamp ns, source ns)`` to log times, monotonic in every channel."""

    def __init__(self, seam_ns=1_000_000_000, gap_ns=1_000_000_000):
        self.seam_ns, self.gap_ns = seam_ns, gap_ns
        self._offsets = [0]         # ns, per epoch
        self._opened = [None]       # source timestamp of the message that opened each epoch
        self._channels = {}         # topic -> (epoch, last stamp ns)
        self.newest = 0             # ns, the newest log time given
        self._base = None           # (source ns, log time ns) of the last time-base message

    @property
    def epoch(self):
        return len(self._offsets) - 1

    def log_time(self, topic, stamp, source):
        """The log time of a message of ``topic`` stamped ``stamp``, published at ``source``."""
        epoch, last = self._channels.get(topic, (self._epoch_at(source), stamp))
        if stamp < last and epoch == self.epoch:
            self._offsets.append(self.newest + self.seam_ns)
            self._opened.append(source)
        if epoch < self.epoch and (stamp < last or source >= self._opened[-1]):
            epoch = self.epoch
        self._channels[topic] = (epoch, stamp)
        log = stamp + self._offsets[epoch]
        self.newest = max(self.newest, log)
        return log

    def _epoch_at(self, source):
        """The epoch of a channel's first message: the last one opened before it was sent."""
        return max(e for e, opened in enumerate(self._opened) if e == 0 or opened <= source)

    def time_base(self, topic, stamp, source):
        """:meth:`log_time` of a time-base message and the :class:`Gap` it ends, or None."""
        epoch = self._channels.get(topic, (self._epoch_at(source), 0))[0]
        log = self.log_time(topic, stamp, source)
        last, self._base = self._base, (source, log)
        new_sim = self._channels[topic][0] != epoch     # opened here or by another channel
        if last is None or (source - last[0] <= self.gap_ns and not new_sim):
            return log, None
        return log, Gap(wall=(source - last[0]) * 1e-9, log=(log - last[1]) * 1e-9,
                        new_sim=new_sim, stamp=stamp * 1e-9)
