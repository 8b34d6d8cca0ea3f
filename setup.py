"""Build script for the ramming_sim ament_python package (used by colcon and pip)."""

from glob import glob
import os
import subprocess
import sys

from setuptools import find_packages, setup
from setuptools.command.install import install

PACKAGE = 'ramming_sim'


class InstallWithKernels(install):
    """``install``, then the compile of the physics core into the installed copy.

    colcon builds an ament_python package with ``setup.py install``, so after
    ``colcon build`` the first ``ros2 run ramming_sim sim`` takes the native
    kernels (ramming_sim.core.native: no numba at all) or numba's cached ones,
    instead of compiling them (a minute or two; the build takes that and about
    two minutes more for the native module). A staged install (``--root``:
    wheels, distribution packages) runs elsewhere, maybe on another CPU, and
    compiles at its first run.
    """

    def run(self):
        super().run()
        if self.root:
            return
        path = os.pathsep.join([self.install_lib, *filter(None, [os.environ.get('PYTHONPATH')])])
        # run from install_lib: ``-m`` puts the working directory, the source tree, first
        subprocess.run([sys.executable, '-m', PACKAGE + '.core.precompile'], check=True,
                       cwd=self.install_lib, env={**os.environ, 'PYTHONPATH': path})


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={PACKAGE: ['data/*.csv']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', glob('config/*')),
        ('share/' + PACKAGE + '/launch', glob('launch/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    cmdclass={'install': InstallWithKernels},
    maintainer='ramming_sim developers',
    maintainer_email='dev@ramming-sim.org',
    description='Icebreaker ramming simulation in thick ice, with ROS 2 nodes and a batch CLI.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'sim = ramming_sim.nodes.sim:main',
            'autopilot = ramming_sim.nodes.autopilot:main',
            'recorder = ramming_sim.nodes.recorder:main',
            'replay = ramming_sim.nodes.replay:main',
            'telegraph = ramming_sim.nodes.telegraph:main',
            'ramming-sim = ramming_sim.cli.main:main',
        ],
    },
)
