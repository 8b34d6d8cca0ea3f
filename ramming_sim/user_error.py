"""The one kind of error a user must fix: bad input, or a place a command cannot write to.

The reader, the writer and the batch commands raise a :class:`UserError`
(or a subclass) with a one-line message naming the file, field or flag and
what is allowed; ``ramming-sim`` turns it into that line on stderr and exit
status 2, in one place (:func:`ramming_sim.cli.main.main`). It imports
nothing, so catching it costs the fast ``--help`` nothing.
"""


class UserError(ValueError):
    """Bad input or an unusable output place; the message is one line for the user."""
