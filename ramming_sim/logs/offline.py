"""The campaign's bag: the sim node's topics written from the core, with no ROS process.

:class:`CampaignBagRecorder` runs a campaign (:meth:`CampaignBagRecorder.run`,
the core's :func:`~ramming_sim.core.ram.campaign_steps`, which calls no
writer) and takes what its steps yield: after every 0.01 s sample it writes
the topics the publish schedule of :mod:`ramming_sim.ros.topics` makes due at
that step, built by :mod:`ramming_sim.ros.messages` and stamped in simulated
time, exactly as the live ``sim`` node publishes them (the wall-clock
``diagnostics`` excepted). The scenario record goes in first, so even a cut
file rebuilds the scene; the ram start times go in at the end.
"""

from ..core import Simulator
from ..core.ram import RAM_START, campaign_steps, finish
from ..ros.messages import build_serialized
from ..ros.topics import PublishSchedule, topic_table
from .bag_writer import BagWriter
from .scene import CAMPAIGN_RECORD, SCENARIO_RECORD, campaign_record, scenario_record
from .schemas import type_name_of


def absolute(name, namespace='/'):
    """A topic name of the table resolved in ``namespace`` (``odom`` -> ``/odom``)."""
    return name if name.startswith('/') else namespace.rstrip('/') + '/' + name


class CampaignBagRecorder:
    """Write a campaign as the bag a live recording of the sim node would give.

    ``profile``: (file named, :class:`~ramming_sim.core.profile.ThicknessProfile`)
    of a campaign on one, for the scenario record.
    """

    def __init__(self, path, scenario, publish_rate=100.0, overwrite=False, profile=None):
        self.writer = BagWriter(path, overwrite=overwrite)
        self.dt = scenario.sim.dt
        topics = [t for t in topic_table(publish_rate) if not t.live_only]
        self.schedule = PublishSchedule(topics, self.dt)
        for topic in topics:
            self.writer.add_topic(absolute(topic.name), type_name_of(topic.type),
                                  [topic.qos.profile()])
        self.writer.add_metadata(SCENARIO_RECORD, scenario_record(scenario, profile=profile))
        self.thrust = None
        self.ram_starts = []

    def _step(self, sim):
        return int(round(sim.time / self.dt))

    def _stamp(self, step):
        return int(round(step * self.dt * 1e9))

    def run(self, scenario, thrust, rams, keep_frames=False, profile=None):
        """:func:`~ramming_sim.core.ram.run_campaign`, every step written: its Campaign."""
        sim = Simulator(scenario, profile)

        def take(item):
            kind, index = item
            if kind == RAM_START:
                self.ram_started(sim, index)
            else:
                self.sample(sim)
        return finish(campaign_steps(sim, thrust, rams, keep_frames), take)

    def ram_started(self, sim, index):
        """Remember where ram ``index`` starts (the stamp of the state it starts from)."""
        self.ram_starts.append(self._stamp(self._step(sim)))

    def sample(self, sim):
        """Write every topic due at the simulator's current step."""
        step = self._step(sim)
        ns = self._stamp(step)
        self.thrust = sim.sample.thrust
        for topic in self.schedule.due(step):
            self.writer.write(absolute(topic.name),
                              ns, build_serialized(topic.name, sim, ns))

    def close(self):
        """Finish the bag with the ram start times; after a failed write, leave it as it is.

        A Ctrl-C meanwhile waits for the end (:attr:`BagWriter.hold`): between the
        record and the close it would leave the bag without its summary.
        """
        with self.writer.hold:
            if self.writer.failed is None:
                self.writer.add_metadata(CAMPAIGN_RECORD,
                                         campaign_record(self.thrust or 0.0, self.ram_starts))
            self.writer.close()
