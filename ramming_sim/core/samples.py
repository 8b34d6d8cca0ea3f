"""Many 0.01 s samples in one compiled call, each recorded: the ram protocol batched.

A campaign that keeps no bag and no frames needs nothing of the state
between samples but what :func:`run_samples` records of each: time, the
ship's pose and velocity, the step outputs averaged over the sample and the
number of live floes. Each sample is one :func:`~ramming_sim.core.step.run_steps`
call of the same steps, so the states and outputs are those of sampling one
:meth:`~ramming_sim.core.simulator.Simulator.advance` call at a time, bit for
bit (a test compares the two campaigns).
"""

from .jit import njit
from .model import N_OUT, SHIP
from .step import DONE, run_steps

#: columns of a sample's record: time (s), x, z, pitch (rad, bow-up), vx, vz, pitch rate of
#: the ship, then the N_OUT step outputs averaged over the sample, then the live floes
REC_TIME, REC_X, REC_Z, REC_PITCH, REC_VX, REC_VZ, REC_RATE = range(7)
REC_OUT = 7
REC_FLOES = REC_OUT + N_OUT
REC_FIELDS = REC_FLOES + 1


@njit(cache=True)
def run_samples(m, d, thrust, steps, n_samples, mean, record):
    """Up to ``n_samples`` samples of ``steps`` steps each; row k of ``record`` is sample k.

    Stops at the first sample that :func:`~ramming_sim.core.step.run_steps`
    does not complete in one call (a break where the ice ahead must be laid
    from Python, a full event buffer, an instability): that sample is not
    recorded and the state is within it. Returns the samples recorded.
    """
    for k in range(n_samples):
        taken, reason = run_steps(m, d, thrust, steps, mean)
        if taken < steps or reason != DONE:
            return k
        record[k, REC_TIME] = d.time[0]
        for i in range(3):
            record[k, REC_X + i] = d.q[SHIP, i]
            record[k, REC_VX + i] = d.v[SHIP, i]
        for i in range(N_OUT):
            record[k, REC_OUT + i] = mean[i]
        record[k, REC_FLOES] = d.alive[1:].sum()
    return n_samples
