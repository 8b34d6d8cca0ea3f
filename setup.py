"""Build script for the ramming_sim ament_python package (used by colcon and pip)."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'ramming_sim'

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
