"""The ``autopilot`` node itself, imported with rclpy only when it runs (see :mod:`.autopilot`)."""

import math
import time

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import Float64, String

from ..control.autopilot import DONE, Autopilot, AutopilotSettings
from ..control.samples import SamplePairer
from ..control.supervision import RateMeter, Watchdog
from ..conventions import core_pitch, rep103_pitch, seconds, stamp_ns, world_vx

# the core (numba) loads here, before any subscription, not in Autopilot.update at the first
# sample: that import held the node 2-3 s with odom queueing, so it took the first samples late
from ..core import ram  # noqa: F401
from ..node_settings import AUTOPILOT_NAME as NODE_NAME
from ..node_settings import AUTOPILOT_SETTINGS as SETTINGS
from ..ros import ram_result
from ..ros.bursts import subscribe_in_bursts
from ..ros.node_params import CheckedParameters, declare_settings
from ..ros.topics import Qos

EXIT_LINK_LOST = 3
#: reliable, deep enough for 10 s of 100 Hz samples while the node is busy
SAMPLE_QOS = Qos(depth=1000).profile()
PHASE_QOS = Qos(transient_local=True, depth=1).profile()
#: wall seconds to wait for the sim to report the final 0 N applied
STOP_CONFIRM_TIMEOUT = 1.0
#: s wall: how long an exiting node waits for its readers to acknowledge its last results
RESULTS_ACK_TIMEOUT = 2.0
SPIN_TIMEOUT = 0.05     # s wall


class AutopilotNode(CheckedParameters, Node):
    """Adapter between the sim's topics and an :class:`Autopilot`."""

    def __init__(self):
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True)
        values = declare_settings(self, SETTINGS, read_only=True)
        self.values = values
        self.pilot = Autopilot(AutopilotSettings(
            ahead_thrust=values['ahead_thrust'], astern_thrust=values['astern_thrust'],
            backing_distance=values['backing_distance'], rams=values['rams'],
            stop_speed=values['stop_speed'], stop_duration=values['stop_duration'],
            ram_time_limit=values['ram_time_limit'],
            bow_offset=(values['bow_offset_x'], values['bow_offset_z'])))
        self.pairer = SamplePairer()
        self.watchdog = Watchdog(values['odom_timeout'])
        self.command_watchdog = Watchdog(values['command_timeout'])
        self.holding_back = False   # odom silent for command_timeout: no thrust_cmd
        self.last_stamp = None      # ns, of the last odom
        self.new_sim = None         # 'went back from ...' once odom came from a new sim
        self.meter = RateMeter()
        self.samples = 0
        self.first_time = math.nan   # s, stamp of the first paired sample
        self.sim_time = 0.0
        self.stopped = False        # set by stop_ship: samples no longer steer
        self.sent = None            # (thrust N, wall s) of the last command
        self.next_progress = time.monotonic()
        self.thrust_pub = self.create_publisher(Float64, 'thrust_cmd', 10)
        self.phase_pub = self.create_publisher(String, '~/phase', PHASE_QOS)
        self.ram_pub = self.create_publisher(DiagnosticStatus, '~/ram', ram_result.QOS.profile())
        # in bursts: one message per executor callback lost 15 % of odom under load
        subscribe_in_bursts(self, Odometry, 'odom', lambda msg, _: self._on_odom(msg),
                            SAMPLE_QOS)
        subscribe_in_bursts(self, WrenchStamped, 'ice_force', lambda msg, _: self._on_ice(msg),
                            SAMPLE_QOS)
        self.phase_pub.publish(String(data=self.pilot.phase))
        self.get_logger().info(
            f'ready: {values["rams"] or "unlimited"} rams, ahead {values["ahead_thrust"]:g} N, '
            f'astern {values["astern_thrust"]:g} N, backing distance '
            f'{values["backing_distance"]:g} m')

    @property
    def finished(self):
        return self.pilot.phase == DONE

    def link_lost(self, wall):
        return self.watchdog.expired(wall)

    def silent(self, wall):
        """Whether odom has been silent for command_timeout; the change is logged once."""
        if not self.holding_back and self.command_watchdog.expired(wall):
            self.holding_back = True
            self.get_logger().warning(
                f'odom silent for {self.values["command_timeout"]:g} s: no thrust_cmd until '
                'it comes back (the sim keeps the last order, or drops it after its '
                'thrust_cmd_timeout)')
        return self.holding_back

    # --- samples ------------------------------------------------------------------------
    def _on_odom(self, msg):
        now = time.monotonic()
        silence = self.watchdog.feed(now)
        self.command_watchdog.feed(now)
        if self.holding_back:
            self.holding_back = False
            self.get_logger().info(f'odom back after {silence:.1f} s: commanding again')
        stamp = stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if self.last_stamp is not None and stamp < self.last_stamp and self.new_sim is None:
            self.new_sim = (f'simulated time went back from {seconds(self.last_stamp):.2f} s '
                            f'to {seconds(stamp):.2f} s')
        self.last_stamp = stamp
        q = msg.pose.pose.orientation
        pitch = rep103_pitch(q.x, q.y, q.z, q.w)
        v = msg.twist.twist.linear
        self._take(self.pairer.odom(stamp, msg.pose.pose.position.x, pitch,
                                    world_vx(v.x, v.z, core_pitch(pitch))))

    def _on_ice(self, msg):
        f = msg.wrench.force
        self._take(self.pairer.ice(stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec),
                                   f.x != 0.0 or f.y != 0.0 or f.z != 0.0))

    def _take(self, samples):
        if self.stopped or self.new_sim:
            return
        for sample in samples:
            phase = self.pilot.phase
            summary = self.pilot.update(sample)
            self.samples += 1
            if self.samples == 1:
                self.first_time = sample.time
            self.sim_time = sample.time
            if summary is not None:
                self.ram_pub.publish(ram_result.status(summary))
                self.get_logger().info(summary.line())
            if self.pilot.phase != phase:
                self.phase_pub.publish(String(data=self.pilot.phase))
        if samples:
            self.command(time.monotonic())

    # --- outputs ------------------------------------------------------------------------
    def command(self, wall, force=False):
        """Publish the pilot's thrust if it changed, or every command_period, or if forced.

        Nothing but a forced command before the first sample (a restarted node
        would order astern before it sees the ship) and while odom is
        :meth:`silent`.
        """
        thrust = self.pilot.thrust
        if not force and (self.samples == 0 or self.silent(wall)):
            return
        if (force or self.sent is None or self.sent[0] != thrust
                or wall - self.sent[1] >= self.values['command_period']):
            self.thrust_pub.publish(Float64(data=thrust))
            self.sent = (thrust, wall)

    def progress(self, wall):
        """Log the progress line every progress_period of wall time."""
        if wall < self.next_progress:
            return
        self.next_progress = wall + self.values['progress_period']
        factor = self.meter.measure(wall, self.sim_time)
        rams = self.values['rams']
        self.get_logger().info(
            f'progress: ram {self.pilot.current_ram} of {rams or "unlimited"}, '
            f'{self.pilot.phase}, simulated time {self.sim_time:.1f} s, '
            f'real-time factor {factor:.1f}')

    def stop_ship(self, executor, reason):
        """Command 0 thrust until the sim reports 0 N applied on ``thrust`` (or a timeout).

        While odom is silent the 0 N goes out once, not repeated into the void.
        A 0 N on ``thrust`` can also be a new sim's own initial one, published
        before it applied an older order of this node; so before the node
        exits, its 0 N is waited on until the sim's reader has acknowledged
        it, as its results are. The sim applies orders in the order they were
        sent, so once the 0 N is acknowledged it is the order that stands.
        """
        self.stopped = True
        self.pilot.thrust = 0.0
        applied = []
        self.create_subscription(Float64, 'thrust', lambda msg: applied.append(msg.data),
                                 SAMPLE_QOS)
        end = time.monotonic() + STOP_CONFIRM_TIMEOUT
        self.command(time.monotonic(), force=True)
        while not (applied and applied[-1] == 0.0) and time.monotonic() < end:
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
            self.command(time.monotonic())
        confirmed = 'applied' if applied and applied[-1] == 0.0 else 'not confirmed by the sim'
        # a result published just before the exit dies with the node unless its readers
        # (the sim, the recorder, the demo) have it: transient local lasts only as long as
        # the writer
        for publisher in (self.thrust_pub, self.ram_pub, self.phase_pub):
            publisher.wait_for_all_acked(Duration(seconds=RESULTS_ACK_TIMEOUT))
        self.get_logger().info(
            f'stopped ({reason}): thrust_cmd 0 N sent, {confirmed}; '
            f'{self.pilot.rams_done} rams, {self.samples} samples from '
            f'{self.first_time:.2f} s, {self.pairer.missed} odom missed, '
            f'{self.pairer.dropped} unpaired')


def run(node, stop):
    """Spin until done, stopped, odom is lost or a new sim; stop the ship; the exit code.

    A new sim (after a kill: its time restarts, the ship at its start state)
    is not a continuation of the cycle in progress, so the node stops it and
    exits as on a lost link.
    """
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    while True:
        wall = time.monotonic()
        if stop.requested:
            node.stop_ship(executor, stop.signal_name)
            return 0
        if node.finished:
            node.stop_ship(executor, 'done')
            return 0
        if node.link_lost(wall):
            node.get_logger().error(f'odom silent for {node.values["odom_timeout"]:g} s')
            node.stop_ship(executor, 'odom lost')
            return EXIT_LINK_LOST
        if node.new_sim:
            node.get_logger().error(f'odom from a new sim: {node.new_sim}')
            node.stop_ship(executor, 'new sim')
            return EXIT_LINK_LOST
        node.command(wall)
        node.progress(wall)
        executor.spin_once(timeout_sec=SPIN_TIMEOUT)
