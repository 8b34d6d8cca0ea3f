"""launch/ramming.launch.xml names real executables and installed files.

`ros2 launch` is not installable from PyPI, so the file is checked statically: every node
must be one of ours, and every `$(find-pkg-share ramming_sim)/<path>` must exist in the
checkout where setup.py's data_files install share/ramming_sim/<path> from.
"""

import re
import xml.etree.ElementTree as ET

from package_facts import CHECKOUT, EXECUTABLES
import yaml

from ramming_sim.scenario_file import NODE_NAME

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


def test_node_names_are_those_the_parameter_file_and_the_tools_expect():
    """The parameter file addresses the node ``ramming_sim``: renamed, it would get none."""
    names = {node.get('exec'): node.get('name')
             for node in ET.parse(LAUNCH_FILE).getroot().iter('node')}
    assert names == {'sim': NODE_NAME, 'autopilot': 'autopilot', 'recorder': 'recorder'}
    document = yaml.safe_load((CHECKOUT / 'config' / 'shirase_ii.yaml').read_text())
    assert [key.split('/')[-1] for key in document] == [NODE_NAME]
