"""Output paths of the batch commands, checked before any work is done.

A command that would compute for minutes and then fail to write, or
silently replace a file, loses work or a record. :func:`new_file` refuses
an existing file unless ``--overwrite`` is given (never the command's own
input) and a place where no file can be created; :func:`new_files_in`
refuses a directory that already holds a file the command would write into
it; :func:`distinct` refuses two outputs on one path; :func:`writable_dir`
creates a directory and proves it writable; :func:`writing` names the flag and
the path of a write that fails (a full disk). They
raise a :class:`~ramming_sim.user_error.UserError` naming the flag and the
path. Every output flag parses with :class:`~.paths.PathArgument`, which refuses
an empty path (``--out ''``), that would otherwise read as no output at all.
"""

import contextlib
import os
import re
import tempfile

from ..user_error import UserError

OVERWRITE_HELP = 'replace existing output files (without it they are refused)'


def add_overwrite_argument(parser):
    parser.add_argument('--overwrite', action='store_true', help=OVERWRITE_HELP)


def _probe(directory, flag, path):
    try:
        with tempfile.TemporaryFile(dir=directory or '.'):
            pass
    except OSError as error:
        raise UserError(f'{flag} {path}: cannot write there ({error.strerror}); '
                        'give a path in a writable directory') from None


def _within(path, other):
    path, other = os.path.realpath(path), os.path.realpath(other)
    return os.path.commonpath([path, other]) == other


def new_file(path, flag, overwrite=False, inputs=()):
    """Refuse ``path`` as the output of ``flag`` unless a new file can be written there.

    ``inputs`` are the command's input files and directories: the output may
    be neither one of them nor inside one (a bag directory), overwrite or not.
    """
    if os.path.isdir(path):
        raise UserError(f'{flag} {path}: is a directory; give a file name')
    if any(_within(path, i) for i in inputs):
        raise UserError(f'{flag} {path}: is or is inside the input; give another file name')
    if os.path.lexists(path):
        if not overwrite:
            raise UserError(f'{flag} {path}: exists; refusing to overwrite it '
                            '(--overwrite replaces it)')
    _probe(os.path.dirname(path), flag, path)


def new_files_in(directory, flag, overwrite=False, names=(), patterns=(), inputs=()):
    """Refuse ``flag``'s ``directory`` if it holds a file the command would write into it.

    Those are ``names`` and the names that match one of ``patterns`` (regular
    expressions of a whole name); other files in it are fine. Unless
    ``overwrite``, an existing one is refused; a directory by such a name always
    is, and so is one of the command's ``inputs``, overwrite or not. Nothing is
    created: a directory that does not exist holds nothing.
    """
    if not os.path.isdir(directory):
        return
    for name in sorted(os.listdir(directory)):
        if name not in names and not any(re.fullmatch(p, name) for p in patterns):
            continue
        path = os.path.join(directory, name)
        if os.path.isdir(path):
            raise UserError(f'{flag} {directory}: {name} in it is a directory, where the '
                            'command writes a file; give another directory')
        if any(_within(path, i) for i in inputs):
            raise UserError(f'{flag} {directory}: {name} in it is an input of the command, '
                            'which it would write over; give another directory')
        if not overwrite:
            raise UserError(f'{flag} {directory}: {name} exists in it; refusing to overwrite '
                            'it (--overwrite replaces it)')


@contextlib.contextmanager
def writing(flag, path):
    """A failed write of ``flag``'s ``path`` (a full disk) as a UserError naming both."""
    try:
        yield
    except OSError as error:
        raise UserError(f'{flag} {path}: cannot write it ({error.strerror or error})') from None


def distinct(*outputs):
    """Refuse two of ``outputs`` ((flag, path) pairs, a path None if not given) on one path:
    each would overwrite or fill the other's (a CSV where the bag goes, figures in it)."""
    given = [(flag, path) for flag, path in outputs if path]
    for k, (flag, path) in enumerate(given):
        for other, other_path in given[k + 1:]:
            if os.path.realpath(path) == os.path.realpath(other_path):
                raise UserError(f'{flag} and {other} are both {path}: give two paths')


def writable_dir(path, flag):
    """Create directory ``path`` of ``flag`` (an existing one is fine) and prove it writable."""
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as error:
        raise UserError(f'{flag} {path}: cannot create the directory ({error.strerror}); '
                        'give a path in a writable directory') from None
    _probe(path, flag, path)
