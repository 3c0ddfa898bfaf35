# Used by catkin_python_setup() only; do not run it by hand.
import os

from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import find_packages, setup

setup(**generate_distutils_setup(
    packages=find_packages(os.path.dirname(os.path.abspath(__file__)),
                           include=["mctrl_node", "mctrl_node.*"]),
    package_dir={"": "."}))
