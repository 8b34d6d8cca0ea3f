"""The ``ramming_sim`` node itself (see :mod:`.sim`): steps the core on a steady timer, publishes.

A thin adapter. Per wall tick the node advances the core by whole publish
periods (as many as the real-time factor asks, within a wall budget), and
after each period publishes the topics the :class:`PublishSchedule` says are
due, built by :mod:`ramming_sim.ros.messages`. Simulated time is
``epoch + steps * dt``: an epoch starts at every ``~/reset`` (the core
restarts at 0 s, the node's clock carries on) and at every change of
``publish_rate``, so stamps never go backwards and are exact multiples of
the publish period within an epoch. See docs/ros_interface.md.
"""

import math
import time

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger

from ..conventions import per_metre
from ..core import NumericalInstabilityError, Simulator
from ..core.simulator import PLATE_ICE
from ..node_settings import PROFILE, PROFILE_POINTS
from ..params import ParameterError
from ..ros import messages
from ..ros.node_params import CheckedParameters, coerce, declare, is_double, validate
from ..ros.pacing import TICK_BUDGET, Pacer
from ..ros.topics import CLOCK_TOPIC, DEFAULT_QOS, PublishSchedule, topic_table
from ..scenario_file import NODE_NAME

#: wall period of the stepping timer (s)
TICK_PERIOD = 0.01
#: wall seconds between two repeats of the same command warning
WARN_THROTTLE = 1.0
#: the dotted names of the ice parameters the plate carries itself: these apply from the
#: next crack (:meth:`~ramming_sim.core.simulator.Simulator.set_ice`), the other ice.* at ~/reset
PLATE_ICE_NAMES = frozenset(f'ice.{name}' for name in PLATE_ICE)
SIM_TIME_REFUSED = ('use_sim_time: the sim node is the clock source and cannot run on '
                    'simulated time; leave use_sim_time false for it')


class SimNode(CheckedParameters, Node):
    """Owns one :class:`Simulator`; converts its state to ROS messages.

    A set_parameters request is checked value by value first
    (:class:`CheckedParameters`), then as a whole (:meth:`_check`).
    ``read_profile(path, snow)``: the :class:`~ramming_sim.core.profile.ThicknessProfile`
    of the ice of the file that ``ice.thickness_profile`` names, under the
    start-up ``ice.snow_thickness`` (a :class:`ParameterError` if it gives
    none); the executable passes the log reader's.
    """

    def __init__(self, read_profile):
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True)
        if self.get_parameter('use_sim_time').value:
            raise ParameterError(SIM_TIME_REFUSED)
        self.values, scenario = declare(self)
        self.profile = (read_profile(self.values[PROFILE], scenario.ice.snow_thickness)
                        if self.values[PROFILE] else None)
        if self.profile is not None:
            # what the file held, for the recorder's scenario record (the file may change)
            self.declare_parameter(
                PROFILE_POINTS, self.profile.flat(),
                ParameterDescriptor(name=PROFILE_POINTS, read_only=True,
                                    description=f'the points of {PROFILE}: x0, h0, x1, h1, '
                                                '... [m]'))
        self.sim = Simulator(scenario, self.profile)
        Simulator(scenario).advance(1, 0.0)     # load the compiled core before the clock runs
        self.pending = scenario
        self.command = 0.0          # N, last valid command after clamping
        self.command_ns = 0         # simulated time of the last valid command
        self.command_timeouts = 0
        self.applied = 0.0          # N, whole ship, the thrust of the last advance
        self.clamped = 0
        self.rejected = 0
        self.paused = False
        self.fault = ''
        self.step_wall = 0.0        # s of wall time spent in the core
        self.steps_total = 0
        self.epoch_ns = 0
        self.steps = 0
        self.schedule = None
        self._new_epoch(0)
        self.pacer = Pacer(self.values['sim.real_time_factor'], time.monotonic(), 0)
        self._window = (time.monotonic(), 0)
        self.publishers_by_topic = {
            t.name: self.create_publisher(t.type, t.name, t.qos.profile())
            for t in self.schedule.topics}
        self.create_subscription(Float64, 'thrust_cmd', self._on_thrust, DEFAULT_QOS.profile())
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/pause', self._on_pause)
        self.add_pre_set_parameters_callback(self._coerce)
        self.add_on_set_parameters_callback(self._check)
        self.add_post_set_parameters_callback(self._apply)
        self.create_timer(TICK_PERIOD, self._tick, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._publish(self.schedule.due(0))
        self.get_logger().info(
            f'ready: dt = {scenario.sim.dt:g} s, real-time factor '
            f'{self.values["sim.real_time_factor"]:g}, ice '
            + (f'{scenario.ice.thickness:g} m' if self.profile is None else
               f'from {self.values[PROFILE]} ({len(self.profile.x)} points)'))

    def deliver_published(self, timeout):
        """Wait, at most ``timeout`` s of wall time in all, until every reliable reader
        has acknowledged every message still in the sim's writers; True if they did.

        A writer's samples die with it, and a reader behind it (a recorder starved
        of CPU, whose transport dropped what it could not queue) gets a dropped
        sample, and every later one, only when the writer sends it again after its
        next heartbeat (Fast DDS: every 3 s). A sim stopped with its recorder (one
        Ctrl-C for a launch) would otherwise leave the bag without its end.
        """
        end = time.monotonic() + timeout
        for publisher in self.publishers_by_topic.values():
            left = end - time.monotonic()
            if left <= 0.0 or not publisher.wait_for_all_acked(Duration(seconds=left)):
                return False
        return True

    # --- simulated time -----------------------------------------------------------------
    @property
    def now_ns(self):
        """Simulated time of the node (ns): never goes backwards."""
        return self.epoch_ns + round(self.steps * self.sim.scenario.sim.dt * 1e9)

    def _new_epoch(self, start_ns):
        self.epoch_ns = start_ns
        self.steps = 0
        self.schedule = PublishSchedule(topic_table(self.values['publish_rate']),
                                        self.sim.scenario.sim.dt)

    # --- stepping -----------------------------------------------------------------------
    def _tick(self):
        if self.paused or self.fault:
            return
        start = time.monotonic()
        target = self.pacer.target_ns(start, self.now_ns)
        while ((target is None or self.now_ns < target)
               and time.monotonic() - start < TICK_BUDGET and self.context.ok()
               and self._advance_period()):
            pass

    def _applied_thrust(self):
        """The held command within the current limits (N, whole ship)."""
        return min(max(self.command, -self.values['thrust_limit_astern']),
                   self.values['thrust_limit_ahead'])

    def _expire_command(self):
        """Drop a standing order to zero after ``thrust_cmd_timeout`` without commands."""
        timeout = self.values['thrust_cmd_timeout']
        if timeout > 0.0 and self.command != 0.0 and (
                self.now_ns - self.command_ns >= round(timeout * 1e9)):
            self.command_timeouts += 1
            self.get_logger().warning(
                f'no thrust_cmd for {timeout:g} s of simulated time (thrust_cmd_timeout): '
                f'thrust {self.command:g} N set to zero')
            self.command = 0.0

    def _advance_period(self):
        """Advance to the next publish step and publish; False after a numerical fault."""
        target = self.schedule.next_due(self.steps)
        n = target - self.steps
        start = time.perf_counter()
        self._expire_command()
        self.applied = self._applied_thrust()
        try:
            self.sim.advance(n, per_metre(self.applied, self.sim.scenario.ship.breadth))
        except NumericalInstabilityError as error:
            self.fault = str(error)
            self.get_logger().error(f'{error}; stepping stops until ~/reset')
            return False
        self.step_wall += time.perf_counter() - start
        self.steps_total += n
        self.steps = target
        self._publish(self.schedule.due(target))
        return True

    def _publish(self, topics):
        ns = self.now_ns
        for topic in topics:
            if topic.name == CLOCK_TOPIC and not self.values['publish_clock']:
                continue
            if topic.name == 'diagnostics':
                msg = self._diagnostics(ns)
            elif topic.name == 'thrust':    # the command as applied, not (N/m) * breadth
                msg = Float64(data=self.applied)
            else:
                msg = messages.build(topic.name, self.sim, ns)
            self.publishers_by_topic[topic.name].publish(msg)

    def _diagnostics(self, ns):
        wall = time.monotonic()
        window_wall, window_ns = self._window
        self._window = (wall, ns)
        achieved = (ns - window_ns) * 1e-9 / max(wall - window_wall, 1e-9)
        values = {
            'real_time_factor_achieved': f'{achieved:.3f}',
            'real_time_factor_set': f'{self.values["sim.real_time_factor"]:g}',
            'mean_step_cost_us': f'{1e6 * self.step_wall / max(self.steps_total, 1):.2f}',
            'floes': len(self.sim.floes()),
            'commands_clamped': self.clamped,
            'commands_rejected': self.rejected,
            'command_timeouts': self.command_timeouts,
            'lag_dropped_s': f'{self.pacer.dropped_ns * 1e-9:.3f}',
            'simulated_time_s': f'{ns * 1e-9:.3f}',
            'paused': self.paused,
        }
        if self.fault:
            return messages.diagnostics(ns, values, messages.DiagnosticStatus.ERROR, self.fault)
        return messages.diagnostics(ns, values)

    # --- commands and services ----------------------------------------------------------
    def _on_thrust(self, msg):
        value = msg.data
        logger = self.get_logger()
        if not math.isfinite(value):
            self.rejected += 1
            logger.warning(f'thrust_cmd {value} ignored: not a finite number; holding '
                           f'{self.command:g} N', throttle_duration_sec=WARN_THROTTLE)
            return
        self.command = value
        self.command_ns = self.now_ns
        applied = self._applied_thrust()
        if applied != value:
            self.clamped += 1
            logger.warning(f'thrust_cmd {value:g} N clamped to {applied:g} N (limits '
                           f'thrust_limit_astern, thrust_limit_ahead)',
                           throttle_duration_sec=WARN_THROTTLE)
            self.command = applied

    def _on_reset(self, request, response):
        if self.pending != self.sim.scenario:
            self.sim = Simulator(self.pending, self.profile, self.sim.next_floe_id)
        else:
            self.sim.reset()
        self.fault = ''
        ns = self.now_ns
        self._new_epoch(ns)
        response.success = True
        response.message = f'reset at simulated time {ns * 1e-9:.3f} s'
        self.get_logger().info(response.message)
        return response

    def _on_pause(self, request, response):
        self.paused = bool(request.data)
        if not self.paused:
            wall = time.monotonic()
            self.pacer.restart(self.values['sim.real_time_factor'], wall, self.now_ns)
            self._window = (wall, self.now_ns)
        response.success = True
        response.message = (f'{"paused" if self.paused else "running"} at simulated time '
                            f'{self.now_ns * 1e-9:.3f} s')
        return response

    # --- parameters at run time ---------------------------------------------------------
    def _coerce(self, parameters):
        """An integer set for a double parameter becomes a double."""
        return [Parameter(p.name, Parameter.Type.DOUBLE, coerce(p.name, p.value))
                if p.name in self.values and is_double(p.name)
                and isinstance(coerce(p.name, p.value), float) else p
                for p in parameters]

    def _check(self, parameters):
        changed = dict(self.values)
        for p in parameters:
            if p.name == 'use_sim_time' and p.value:
                return self._refuse(SIM_TIME_REFUSED)
            if p.name in changed:
                changed[p.name] = p.value
        try:
            validate(changed)
        except ParameterError as error:
            return self._refuse(str(error))
        return SetParametersResult(successful=True)

    def _refuse(self, reason):
        self.get_logger().warning(f'parameter change refused: {reason}')
        return SetParametersResult(successful=False, reason=reason)

    def _apply(self, parameters):
        """The plate's ice.* now (for ice not yet reached), publish settings now, the rest
        at ~/reset (:data:`~ramming_sim.core.simulator.PLATE_ICE`)."""
        changed = [p.name for p in parameters if p.name in self.values]
        self.values.update({p.name: p.value for p in parameters if p.name in self.values})
        self.pending = validate(self.values)
        if any(name in PLATE_ICE_NAMES for name in changed):
            self.sim.set_ice(self.pending.ice)
        if 'publish_rate' in changed:
            self._new_epoch(self.now_ns)
        if 'sim.real_time_factor' in changed:
            self.pacer.restart(self.values['sim.real_time_factor'], time.monotonic(),
                               self.now_ns)
        later = [n for n in changed if (n.split('.')[0] in ('ship', 'water', 'sim')
                                        and n != 'sim.real_time_factor')
                 or (n.startswith('ice.') and n not in PLATE_ICE_NAMES)]
        if later:
            self.get_logger().info(f'{", ".join(later)} will apply at the next ~/reset')
