"""The ``ramming-sim`` command line: batch work on the physics core, and log tools."""
