"""The topics of the ``sim`` node and when each is due, in simulated time.

API (no rclpy node needed, so offline bag writers can reuse it):

- :class:`Qos`: the QoS of a topic as plain data; :meth:`Qos.profile` makes the
  ``rclpy.qos.QoSProfile`` (imports rclpy.qos, needs no ``rclpy.init``).
- :class:`Topic`: name (relative to the node unless it starts with ``/``),
  message type, rate in Hz of simulated time, QoS, and whether it exists
  only in a live run (``live_only``: wall-clock diagnostics).
- :func:`topic_table` ``(publish_rate)``: every topic of a live run, in order.
- :class:`PublishSchedule` ``(topics, dt)``: topic *i* is published at step
  counts that are multiples of ``round(1 / (rate_i * dt))``, so stamps are
  exact multiples of the publish period. :meth:`PublishSchedule.due` names
  the topics due at a step count; :meth:`PublishSchedule.next_due` gives the
  next step count at which any topic is due (how far to advance the core).

A writer does: ``step = schedule.next_due(step)``; advance the core to it;
``for topic in schedule.due(step)``: build the message with
:func:`ramming_sim.ros.messages.build` and write it stamped ``step * dt``.
"""

from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64
from visualization_msgs.msg import MarkerArray

#: rates of the slow topics, Hz of simulated time
ICE_THICKNESS_RATE = 1.0
FLOES_RATE = 10.0
DIAGNOSTICS_RATE = 1.0
CLOCK_TOPIC = '/clock'     # absolute in every namespace


@dataclass(frozen=True)
class Qos:
    """QoS as data: RELIABLE or BEST_EFFORT, VOLATILE or TRANSIENT_LOCAL, KEEP_LAST depth."""

    reliable: bool = True
    transient_local: bool = False
    depth: int = 10

    def profile(self):
        """The equivalent ``rclpy.qos.QoSProfile``."""
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST, depth=self.depth,
            reliability=(ReliabilityPolicy.RELIABLE if self.reliable
                         else ReliabilityPolicy.BEST_EFFORT),
            durability=(DurabilityPolicy.TRANSIENT_LOCAL if self.transient_local
                        else DurabilityPolicy.VOLATILE))


DEFAULT_QOS = Qos()
CLOCK_QOS = Qos(depth=1)
#: the ship-state topics keep 100 s of 100 Hz history (33 s of wall time at the demo's
#: real-time factor 3): a reliable subscriber (the recorder, the autopilot) starved of
#: CPU while the sim publishes a burst of periods gets a sample lost in transport resent
#: instead of overwritten in the writer's history (1000 lost 16 pitch messages in a
#: CI demo on a loaded machine)
STATE_QOS = Qos(depth=10000)
#: the floe markers keep 100 s of their 10 Hz too: with the paper model's many floes a
#: starved recorder fell three MarkerArrays behind a depth of 10 in a demo
SCENE_QOS = Qos(depth=1000)
#: the 1 Hz topics keep their 100 s as well: at depth 10 a recorder starved beside a second
#: test worker lost /diagnostics messages of a demo at real-time factor 6 (10 s simulated
#: are under 2 s of wall time)
SLOW_QOS = Qos(depth=100)


@dataclass(frozen=True)
class Topic:
    """One published topic: name, message type, rate (Hz of simulated time), QoS."""

    name: str
    type: type
    rate: float
    qos: Qos = DEFAULT_QOS
    live_only: bool = False


def topic_table(publish_rate=100.0):
    """All topics of the ``sim`` node; ``publish_rate`` (Hz) is that of the ship state."""
    return (
        Topic(CLOCK_TOPIC, Clock, publish_rate, CLOCK_QOS),
        Topic('odom', Odometry, publish_rate, STATE_QOS),
        Topic('pitch', Float64, publish_rate, STATE_QOS),
        Topic('ice_force', WrenchStamped, publish_rate, STATE_QOS),
        Topic('ice_force/contact', WrenchStamped, publish_rate, STATE_QOS),
        Topic('ice_force/friction', WrenchStamped, publish_rate, STATE_QOS),
        Topic('thrust', Float64, publish_rate, STATE_QOS),
        Topic('ice_thickness', Float64, ICE_THICKNESS_RATE, SLOW_QOS),
        Topic('floes', MarkerArray, FLOES_RATE, SCENE_QOS),
        Topic('diagnostics', DiagnosticArray, DIAGNOSTICS_RATE, SLOW_QOS, live_only=True),
    )


def period_steps(rate, dt):
    """Whole steps of ``dt`` s between two messages at ``rate`` Hz (at least 1)."""
    return max(1, round(1.0 / (rate * dt)))


class PublishSchedule:
    """Which topics are due at a step count, for a fixed step ``dt`` (s)."""

    def __init__(self, topics, dt):
        self.topics = tuple(topics)
        self.dt = dt
        self.periods = {t.name: period_steps(t.rate, dt) for t in self.topics}

    def due(self, step):
        """The topics due at step count ``step`` (all of them at 0)."""
        return [t for t in self.topics if step % self.periods[t.name] == 0]

    def next_due(self, step):
        """The smallest step count after ``step`` at which some topic is due."""
        return min((step // p + 1) * p for p in self.periods.values())
