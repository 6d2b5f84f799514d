"""Unit tests, laid out as the packages they test: test/unit/<package>/test_<module>.py (a module
path's dots as underscores, e.g. swarm_main.channel.model -> swarm_main/test_channel_model.py;
a suffix names a second aspect of the same module). The folders are packages, so module names may
repeat; pytest puts test/ on sys.path and the shared helpers import as ``unit.nodectx``."""
import os

# The checkout's root (config/, nodes/, launch/ are read from it).
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
