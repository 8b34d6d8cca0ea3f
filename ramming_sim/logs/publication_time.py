"""The simulated time at which an unstamped message was published, for its log time.

A message without a header (``thrust``, ``pitch``, ``thrust_cmd``, ...) says
nothing of the simulated time it belongs to, and messages of different
topics reach a recorder in no fixed order, so "the latest stamp received" is
off by a few publish periods at random. DDS stamps every sample with its
writer's wall clock (the source timestamp, one clock for all processes on a
machine), and the sim publishes ``odom`` before its unstamped topics in each
publish period. So the simulated time of an unstamped message is the stamp
of the last ``odom`` (the time base) published before it, which is known once
an ``odom`` published after it has arrived (each writer's samples arrive in
order). :class:`PublicationTime` holds unstamped messages until then, and
keeps each time-base sample for ``hold`` (10 s) after it arrived, as other
readers may lag behind (a recorder starved of CPU by a sim with many floes
fell more than 1 s behind on ``thrust``); if no later sample comes within
``hold`` of wall time (the sim is paused) it releases them with the latest
simulated time it knows.
"""

import bisect
from collections import deque


class PublicationTime:
    """Pair unstamped messages with the simulated time at their publication.

    Times in ns: ``source`` is a DDS source timestamp, ``sim`` simulated time,
    ``wall`` the recorder's steady clock (any monotonic ns). Every method
    returns the ``(item, log time)`` pairs it released, in arrival order.
    """

    def __init__(self, hold_ns=10_000_000_000):
        self.hold_ns = hold_ns
        self._sources = []      # source stamps of the time-base messages kept, ascending
        self._times = []        # their simulated times
        self._arrivals = []     # and when they arrived (wall)
        self._pending = deque()  # (source, wall, item)
        self.latest = 0         # ns, the newest simulated time known

    def time_base(self, source, sim, wall):
        """A time-base message stamped ``sim``: one writer's, so they arrive in order."""
        self.latest = max(self.latest, sim)
        if not self._sources or source >= self._sources[-1]:
            self._sources.append(source)
            self._times.append(sim)
            self._arrivals.append(wall)
        return self._release(wall)

    def unstamped(self, source, item, wall):
        """An unstamped message published at ``source``; released when its time is known."""
        self._pending.append((source, wall, item))
        return self._release(wall)

    def expire(self, wall):
        """What has been held ``hold`` or longer, at the best time known now."""
        return self._release(wall)

    def flush(self):
        """Everything still held, at the best time known now (the recording ends)."""
        return self._release(None)

    def _time_at(self, source):
        index = bisect.bisect_right(self._sources, source) - 1
        return self._times[max(index, 0)] if self._times else self.latest

    def _release(self, wall):
        out = []
        newest = self._sources[-1] if self._sources else None
        while self._pending:
            source, arrived, item = self._pending[0]
            known = newest is not None and source < newest
            if not known and wall is not None and wall - arrived < self.hold_ns:
                break
            self._pending.popleft()
            out.append((item, self._time_at(source)))
        if wall is not None:
            self._trim(wall)
        return out

    def _trim(self, wall):
        """Forget time-base samples that arrived ``hold`` ago and no held message needs.

        They are kept for ``hold`` after they arrive because a message
        published after one may arrive well after it (another reader).
        """
        needed = self._pending[0][0] if self._pending else None
        drop = 0
        while (drop < len(self._sources) - 1 and wall - self._arrivals[drop] >= self.hold_ns
               and (needed is None or self._sources[drop + 1] <= needed)):
            drop += 1
        if drop:
            del self._sources[:drop], self._times[:drop], self._arrivals[:drop]
