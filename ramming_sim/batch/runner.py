"""Run cases: in this process, on a local process pool, or on a Dask cluster.

Every path calls the same top-level worker on each case (so it pickles to a
worker process): :func:`run_case`, a campaign, for a sweep, or the worker
given (one ram of ``ramming-sim validate``). The results come back sorted by
case index: the table does not depend on where or in which order the cases ran.

The local pool starts its workers from a ``forkserver``: a clean
single-threaded process, so nothing of the parent's threads or locks is
forked, which has preloaded :mod:`.warm` (the compiled kernels, from numba's
on-disk cache), so a worker is ready as soon as it is forked.
"""

from concurrent.futures import ProcessPoolExecutor, as_completed
import multiprocessing

from ..core import NumericalInstabilityError
from ..core.ram import campaign_summary, run_campaign
from .cases import BatchInputError
from .progress import ProgressBar

#: seconds to wait for a Dask scheduler before giving up
CONNECT_TIMEOUT = 10


def run_case(case):
    """One campaign -> its summary dict, plus the case index, its values and any error.

    A numerically unstable case is a result (its ``error`` says why), not an
    exception, so one bad case does not lose the others of a sweep. On a
    thickness profile ``thickness_m`` is None: the scenario's ``ice.thickness``
    was replaced by the profile (the sweep's document names it), not used.
    """
    row = {'case': case.index, 'values': dict(case.values), 'error': None}
    try:
        campaign = run_campaign(case.scenario, case.thrust_kn * 1e3, case.rams,
                                profile=case.profile)
    except NumericalInstabilityError as error:
        row.update(thrust_kN_per_m=case.thrust_kn,
                   initial_speed_m_s=case.scenario.sim.initial_speed, rams=[],
                   avg_penetration_m=None, avg_max_pitch_deg=None, error=str(error))
    else:
        row.update(campaign_summary(case.scenario, case.thrust_kn, campaign))
    row['thickness_m'] = None if case.profile is not None else case.scenario.ice.thickness
    return row


def _in_process(cases, worker):
    for case in cases:
        yield worker(case)


def _local_pool(cases, jobs, worker):
    context = multiprocessing.get_context('forkserver')
    context.set_forkserver_preload([f'{__package__}.warm'])
    with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
        futures = [pool.submit(worker, case) for case in cases]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            for future in futures:
                future.cancel()


def _dask(cases, address, worker):
    from distributed import Client
    from distributed import as_completed as dask_completed

    try:
        client = Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, ValueError) as error:
        raise BatchInputError(f'--scheduler {address}: cannot connect ({error})') from None
    with client:
        futures = client.map(worker, cases, pure=False)
        for future in dask_completed(futures):
            yield future.result()


def run_cases(cases, jobs=1, scheduler=None, progress=True, worker=run_case):
    """Results of ``cases`` sorted by index; ``scheduler`` is a Dask address or None.

    ``worker`` turns one case into its row (a dict with the case's index
    under ``'case'``); it must be a top-level function, to pickle to a worker.

    Without a scheduler, ``jobs`` > 1 runs the cases on that many local
    processes and ``jobs`` == 1 runs them here. ``progress`` draws a
    :class:`ProgressBar` on stderr.
    """
    if scheduler is not None:
        results = _dask(cases, scheduler, worker)
    elif jobs > 1 and len(cases) > 1:
        results = _local_pool(cases, min(jobs, len(cases)), worker)
    else:
        results = _in_process(cases, worker)
    bar = ProgressBar(len(cases)) if progress else None
    rows = []
    for row in results:
        rows.append(row)
        if bar is not None:
            bar.advance()
    if bar is not None:
        bar.close()
    return sorted(rows, key=lambda row: row['case'])
