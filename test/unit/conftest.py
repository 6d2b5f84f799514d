# Unit tests import the ROS-free core from src/ directly; no workspace or master needed.
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', '..', 'src'))
