"""Each ram's result as the autopilot publishes it on ``autopilot/ram``: a DiagnosticStatus.

A :class:`~ramming_sim.control.autopilot.RamSummary` travels as a
``diagnostic_msgs/msg/DiagnosticStatus``, a common-interfaces message that
``ros2 topic echo``, rosbags and any bag viewer show without this package:
``name`` 'ram', ``message`` the summary's log line, ``level`` OK (WARN for a
ram that timed out) and one KeyValue per field, the unit in its key
(:meth:`RamSummary.values`). The publisher is transient local, so a node
that joins late (a recorder, the demo) gets every result so far.
"""

from ..control.autopilot import RamSummary
from .topics import Qos

#: relative to the autopilot's namespace, as ``~/ram`` of the node ``autopilot``
TOPIC = 'autopilot/ram'
TYPE_NAME = 'diagnostic_msgs/msg/DiagnosticStatus'
NAME = 'ram'
#: every result of a long run (a ram takes minutes; 1000 are days of ramming)
QOS = Qos(transient_local=True, depth=1000)


def status(summary):
    """The DiagnosticStatus of a :class:`RamSummary`."""
    from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
    level = DiagnosticStatus.WARN if summary.timed_out else DiagnosticStatus.OK
    return DiagnosticStatus(level=level, name=NAME, message=summary.line(),
                            values=[KeyValue(key=k, value=v) for k, v in summary.values()])


def summary(msg):
    """The :class:`RamSummary` of a ram DiagnosticStatus (a ROS or a decoded bag message)."""
    return RamSummary.from_values((pair.key, pair.value) for pair in msg.values)
