# Installs the ROS-free core packages under src/ (catkin_python_setup reads this).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['swarm_runtime', 'swarm_runtime.batch', 'swarm_runtime.programs',
              'swarm_main', 'swarm_main.channel', 'swarm_main.world', 'swarm_main.nodes',
              'task_allocation', 'task_allocation.nodes', 'pagerank_trust', 'pagerank_trust.nodes', 'analysis'],
    package_dir={'': 'src', 'analysis': 'analysis'},
))
