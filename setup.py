# Installs the ROS-free core packages under src/ (catkin_python_setup reads this).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['swarm_main', 'task_allocation', 'pagerank_trust'],
    package_dir={'': 'src'},
))
