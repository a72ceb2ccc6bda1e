# Installs the rospy helpers in src/polyhedral_exploration (catkin_python_setup).
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["polyhedral_exploration"], package_dir={"": "src"}))
