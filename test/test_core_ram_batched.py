"""Batched rams (samples run 100 at a time in compiled code) are the rams sampled one by one.

The same results, history and final state, bit for bit: floes broken within a
batch, rams that end where a batch was cut short for them (a batch stops at the
ram's earliest end), ice that varies so that every break sends the batch back
to one sample at a time.
"""

import numpy as np
import pytest

from ramming_sim.core.ram import BATCH, SAMPLE_PERIOD, campaign_steps, finish
from ramming_sim.core.simulator import Simulator
from ramming_sim.models import preset
from ramming_sim.params import Scenario

CASES = {
    'paper, 4.5 m: floes in the batches': ('paper', {'ice.thickness': 4.5}, 1),
    'extended, 3.0 m: three rams, none ending on a full batch': (
        'extended', {'ice.thickness': 3.0}, 3),
    'paper, varying ice: breaks stop the batch': (
        'paper', {'ice.thickness': 4.5, 'ice.thickness_sd': 0.4,
                  'ice.thickness_correlation_length': 20.0, 'ice.thickness_seed': 3.0}, 1),
}


def _campaign(model, values, rams, batched):
    sim = Simulator(Scenario().with_values({**preset(model), **values}))
    return finish(campaign_steps(sim, 40e3, rams, batched=batched)), sim


@pytest.mark.parametrize('case', list(CASES))
def test_batched_rams_are_the_rams_sampled_one_by_one(case):
    model, values, rams = CASES[case]
    one, sim_one = _campaign(model, values, rams, batched=False)
    batch, sim_batch = _campaign(model, values, rams, batched=True)
    assert batch.rams == one.rams
    assert batch.history == one.history
    for name, a, b in zip(sim_one.data._fields, sim_one.data, sim_batch.data):
        if name == 'events':   # rows beyond n_events are drained: what is left there differs
            a, b = a[:sim_one.data.n_events[0]], b[:sim_batch.data.n_events[0]]
        assert np.array_equal(a, b, equal_nan=True), name
    # what makes the comparison mean something: breaks, and a ram ending off a full batch
    assert sum(r.floes_broken for r in one.rams) >= 1
    assert any(round(r.duration / SAMPLE_PERIOD) % BATCH for r in one.rams)
