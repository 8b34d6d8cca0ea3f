"""Batch work on the physics core: many campaigns, on local processes or a Dask cluster.

A :class:`~ramming_sim.batch.cases.Case` is one campaign (a scenario, a
thrust and a number of rams). :mod:`.cases` expands ranges and lists of
the command line into cases, :mod:`.montecarlo` draws them from
distributions of parameters, :mod:`.runner` runs them (in this process, a
local process pool or a Dask cluster) and :mod:`.table` writes the table.
"""
