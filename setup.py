# Used by catkin_python_setup() only; do not run it by hand.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(
    packages=["mctrl_node", "mctrl_node.common", "mctrl_node.core", "mctrl_node.ros",
              "mctrl_node.ros2", "mctrl_node.sim", "mctrl_node.tools"],
    package_dir={"": "."}))
