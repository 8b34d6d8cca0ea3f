"""Path arguments of the commands, inputs and outputs alike, and the scheduler's address:
an empty one is refused.

An empty path is no name at all, yet each command read it as "none": ``--config ''``
as the default scenario file, ``--thickness-profile ''`` as no profile, ``--out ''``
as no output or the default directory, ``report ''`` as a bag of no name. Every flag or
positional that names a file or directory parses with :class:`PathArgument`.
"""

import argparse

from ..user_error import UserError


class PathArgument(argparse.Action):
    """``action=`` of a flag or positional that names a file or directory: an empty one is
    refused, naming the flag (a positional: its metavar).

    It raises the :class:`UserError` out of the parser (argparse would print its usage
    too, and takes a type's ValueError, which a UserError is, for its own), and
    :func:`ramming_sim.cli.main.main` makes it the usual one line and exit 2.
    """

    noun, hint = 'path', 'give a file or directory name'

    def __call__(self, parser, namespace, value, option_string=None):
        if not value:
            raise UserError(f'{option_string or self.metavar or self.dest}: an empty '
                            f'{self.noun}; {self.hint}')
        setattr(namespace, self.dest, value)


class AddressArgument(PathArgument):
    """The same for a Dask scheduler's address: ``--scheduler ''`` is no address at all, and
    went on to Dask as one."""

    noun, hint = 'address', 'give one, e.g. tcp://HOST:8786'
