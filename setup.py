# Installs the ROS-free core packages under src/ (catkin_python_setup reads this).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['swarm_main', 'swarm_main.nodes', 'swarm_main.batch', 'task_allocation', 'task_allocation.nodes',
              'pagerank_trust', 'pagerank_trust.nodes'],
    package_dir={'': 'src'},
))
