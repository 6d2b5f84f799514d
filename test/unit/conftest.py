"""Unit tests import the packages of src/ and analysis/ as the workspace installs them
(``source build/setup.bash``), no master needed; nothing in test/ edits sys.path. A session
without the workspace, or with another checkout's, stops here with one line saying so."""
import os

import pytest

from unit import REPO


def pytest_configure(config):
    try:
        import swarm_runtime
    except ImportError:
        raise pytest.UsageError('swarm_runtime is not importable: source build/setup.bash first')
    src = os.path.realpath(os.path.join(REPO, 'src', 'swarm_runtime'))
    if src not in (os.path.realpath(p) for p in swarm_runtime.__path__):
        raise pytest.UsageError('swarm_runtime comes from %s, not this checkout (%s): source its build/setup.bash'
                                % (', '.join(swarm_runtime.__path__), src))
