"""Message definitions and type hashes as rosbag2 stores them in a bag.

rosbag2 (``LocalMessageDefinitionSource``) reads ``share/<pkg>/msg/<Type>.msg``
from the ament prefix and appends every nested type depth-first, each once, in
sorted order, after a line of 80 ``=`` and ``MSG: <pkg>/<Type>``. Readers such
as Foxglove, ``mcap_ros2`` and ``rosbags`` rebuild their decoders from this
text, so it must be complete.
"""

from functools import lru_cache
import importlib
import json
import os
import re

from ament_index_python.packages import get_package_share_directory

from ..ros_env import ensure_ament_prefix

#: field type at the start of a line, as rosbag2 matches it ("pkg/Type[] name")
_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_PRIMITIVES = {'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16',
               'uint16', 'int32', 'uint32', 'int64', 'uint64', 'string'}
_DELIMITER = '=' * 80 + '\n'


class DefinitionNotFoundError(LookupError):
    """No .msg file for a type under the ament prefix."""


def _split(type_name):
    """('pkg', 'Type') of 'pkg/msg/Type' or 'pkg/Type'."""
    parts = type_name.split('/')
    if len(parts) == 2:
        return parts[0], parts[1]
    if len(parts) == 3 and parts[1] == 'msg':
        return parts[0], parts[2]
    raise DefinitionNotFoundError(f'{type_name}: not a message type name')


def _share_file(type_name, extension):
    package, name = _split(type_name)
    ensure_ament_prefix()   # the PyPI wheels' prefix is not on AMENT_PREFIX_PATH by itself
    try:
        share = get_package_share_directory(package)
    except LookupError:
        raise DefinitionNotFoundError(f'{type_name}: package {package} not found') from None
    path = os.path.join(share, 'msg', name + extension)
    if not os.path.isfile(path):
        raise DefinitionNotFoundError(f'{type_name}: no {path}')
    return path


@lru_cache(maxsize=None)
def _text(type_name):
    with open(_share_file(type_name, '.msg'), encoding='utf-8') as stream:
        return stream.read()


def _dependencies(text, package):
    found = set()
    for match in _FIELD_TYPE.finditer(text):
        name = match.group(1)
        if name not in _PRIMITIVES:
            found.add(name if '/' in name else f'{package}/{name}')
    return sorted(found)


@lru_cache(maxsize=None)
def definition(type_name):
    """The full ``ros2msg`` definition of ``pkg/msg/Type``, nested types included."""
    seen = set()

    def append(name):
        text = _text(name)
        for dep in _dependencies(text, _split(name)[0]):
            if dep not in seen:
                seen.add(dep)
                text += '\n' + _DELIMITER + f'MSG: {dep}\n' + append(dep)
        return text

    return append(type_name)


@lru_cache(maxsize=None)
def type_hash(type_name):
    """The RIHS01 type-description hash of a type (from its generated .json)."""
    with open(_share_file(type_name, '.json'), encoding='utf-8') as stream:
        hashes = json.load(stream)['type_hashes']
    package, name = _split(type_name)
    full = f'{package}/msg/{name}'
    return next(h['hash_string'] for h in hashes if h['type_name'] == full)


def type_name_of(msg_class):
    """'pkg/msg/Type' of a generated message class (``nav_msgs.msg.Odometry``)."""
    package = msg_class.__module__.split('.')[0]
    return f'{package}/msg/{msg_class.__name__}'


def message_class(type_name):
    """The generated Python class of 'pkg/msg/Type'."""
    package, name = _split(type_name)
    try:
        return getattr(importlib.import_module(f'{package}.msg'), name)
    except (ImportError, AttributeError):
        raise DefinitionNotFoundError(f'{type_name}: no Python message class') from None


def first_field_type(type_name):
    """The type of the first field of a message ('std_msgs/Header' for a stamped one)."""
    package = _split(type_name)[0]
    for line in _text(type_name).splitlines():
        words = line.split('#')[0].split()
        if len(words) >= 2 and '=' not in line:
            return words[0] if '/' in words[0] or words[0] in _PRIMITIVES \
                else f'{package}/{words[0]}'
    return None
