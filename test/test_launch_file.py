"""launch/ramming.launch.xml names real executables and installed files.

`ros2 launch` is not installable from PyPI, so the file is checked statically: every node
must be one of ours, and every `$(find-pkg-share ramming_sim)/<path>` must exist in the
checkout where setup.py's data_files install share/ramming_sim/<path> from.
"""

import re
import xml.etree.ElementTree as ET

from package_facts import CHECKOUT, EXECUTABLES

LAUNCH_FILE = CHECKOUT / 'launch' / 'ramming.launch.xml'
SHARE_REF = re.compile(r'\$\(find-pkg-share ramming_sim\)/([^\s"$]+)')


def test_nodes_are_our_executables():
    nodes = ET.parse(LAUNCH_FILE).getroot().iter('node')
    launched = {(node.get('pkg'), node.get('exec')) for node in nodes}
    assert {'sim', 'autopilot', 'recorder'} <= {exe for _, exe in launched}
    for pkg, exe in launched:
        assert pkg == 'ramming_sim'
        assert exe in EXECUTABLES


def test_referenced_share_files_exist_in_checkout():
    references = SHARE_REF.findall(LAUNCH_FILE.read_text())
    assert 'config/shirase_ii.yaml' in references
    missing = [ref for ref in references if not (CHECKOUT / ref).is_file()]
    assert not missing, f'referenced but not in the checkout: {missing}'
