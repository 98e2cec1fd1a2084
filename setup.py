"""Installs the Python package person_follower (used by catkin_python_setup)."""
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=[
        'person_follower',
        'person_follower.perception',
        'person_follower.prediction',
        'person_follower.control',
        'person_follower.simulation',
        'person_follower.evaluation',
        'person_follower.diagnostics',
    ],
    package_dir={'': 'src'},
))
