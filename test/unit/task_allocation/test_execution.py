"""The execution node's core (task_allocation.execution.Executor, thesis B.1.4)."""
import re

import pytest

from task_allocation.execution import IDLE, Executor, Step


def test_drive_then_complete_once_then_next():
    ex = Executor(tolerance=1.0)
    assert ex.step(None, None, (0, 0, 0)) == IDLE
    assert ex.step(5, (10.0, 0.0, -5.0), (0.0, 0.0, -5.0)) == Step((10.0, 0.0, -5.0), None, True)
    assert ex.step(5, (10.0, 0.0, -5.0), None) == IDLE                 # no odometry yet
    assert ex.step(5, None, (0.0, 0.0, -5.0)) == IDLE                  # task not known yet
    # Exactly at the tolerance counts as arrived.
    assert ex.step(5, (10.0, 0.0, -5.0), (9.0, 0.0, -5.0)) == Step(None, 5, False)
    # The plan still says 5 until bidding hears of the completion: no second report, no driving.
    assert ex.step(5, (10.0, 0.0, -5.0), (9.5, 0.0, -5.0)) == IDLE
    assert ex.step(6, (12.0, 0.0, -5.0), (9.5, 0.0, -5.0)) == Step((12.0, 0.0, -5.0), None, True)


def test_task_at_own_position_completes_at_once():
    ex = Executor(tolerance=0.5)
    assert ex.step(3, (1.0, 2.0, 3.0), (1.0, 2.0, 3.0)).completed == 3


@pytest.mark.parametrize('bad', [0, -1.0, float('nan'), float('inf'), 'x'])
def test_bad_tolerance(bad):
    with pytest.raises(ValueError, match='^tolerance must be a finite number > 0, got %s$' % re.escape(repr(bad))):
        Executor(bad)
