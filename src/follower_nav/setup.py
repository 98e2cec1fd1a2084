"""Installs the Python package follower_nav (used by catkin_python_setup)."""
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['follower_nav'],
    package_dir={'': 'src'},
))
