"""Run cases: in this process, on a local process pool, or on a Dask cluster.

Every path calls the same top-level worker on each case (so it pickles to a
worker process): :func:`run_case`, a campaign, for a sweep, or the worker
given (one ram of ``ramming-sim validate``). The results come back sorted by
case index: the table does not depend on where or in which order the cases ran.

The local pool starts its workers from a ``forkserver``: a clean
single-threaded process, so nothing of the parent's threads or locks is
forked, which has preloaded :mod:`.warm` (the compiled kernels, from numba's
on-disk cache), so a worker is ready as soon as it is forked.

On Ctrl-C (SIGINT to the whole process group) only the parent acts, else
each process would print a traceback of its own: the forkserver starts
ignoring SIGINT (:func:`_start_forkserver`), as do the workers it forks, and
the workers ignore it anyway (:func:`ignore_interrupt`, their initializer,
for a forkserver started elsewhere); the parent's
KeyboardInterrupt stops the pool (:func:`_stop`), as does any other early end
(a case's exception): no worker goes on running a case nobody waits for, or
outlives the command.
"""

from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import closing
import multiprocessing
from multiprocessing import forkserver
import signal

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


def ignore_interrupt():
    """The pool's initializer: a worker ignores SIGINT, which its parent handles."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _start_forkserver(context):
    """Start the forkserver, preloading :mod:`.warm`, ignoring SIGINT from its first instruction.

    An ignored signal stays ignored across exec (a caught one does not, nor
    does a blocked one in a process spawned by Python), and Python keeps an
    inherited SIG_IGN: so a Ctrl-C in the forkserver's start-up, or while it
    loads the kernels, is no traceback. Here SIGINT is ignored only while the
    forkserver is spawned (not while it loads: that wait is the first
    worker's), and blocked meanwhile, so that one sent then is not lost but
    comes at the unblock, to the handler set back. A forkserver running is kept.
    """
    context.set_forkserver_preload([f'{__package__}.warm'])
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        forkserver.ensure_running()
    finally:
        signal.signal(signal.SIGINT, handler)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def _stop(pool):
    """Cancel the cases not started, end the workers running one and reap them all.

    SIGTERM, since they ignore SIGINT. ProcessPoolExecutor has no call that
    ends its workers before Python 3.14 (``terminate_workers``): its table of
    processes it is. The pool sees them gone and shuts down.
    """
    for process in list((pool._processes or {}).values()):
        process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def _local_pool(cases, jobs, worker):
    context = multiprocessing.get_context('forkserver')
    _start_forkserver(context)
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=context,
                               initializer=ignore_interrupt)
    try:
        futures = [pool.submit(worker, case) for case in cases]
        for future in as_completed(futures):
            yield future.result()
    except BaseException:   # Ctrl-C, a case's exception, or closed before the last result
        _stop(pool)
        raise
    pool.shutdown()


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
    # closed on any end, a Ctrl-C's too: the pool stops now, not when collected; the bar's
    # line is ended, so that what follows it (the one line of an interrupt) has its own
    with closing(results):
        try:
            for row in results:
                rows.append(row)
                if bar is not None:
                    bar.advance()
        finally:
            if bar is not None:
                bar.close()
    return sorted(rows, key=lambda row: row['case'])
