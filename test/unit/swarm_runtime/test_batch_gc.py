"""swarm_runtime.batch.runner.collector_tuned: the event loop's collector settings, undone after."""
import gc

import pytest

from swarm_runtime.batch import runner


def test_the_loop_runs_with_the_tuned_thresholds_and_what_existed_frozen():
    before = gc.get_threshold()
    with runner.collector_tuned():
        assert gc.get_threshold() == runner.GC_THRESHOLDS
        assert gc.get_freeze_count() > 0
    assert gc.get_threshold() == before and gc.get_freeze_count() == 0


def test_settings_are_undone_when_the_loop_raises():
    before = gc.get_threshold()
    with pytest.raises(RuntimeError):
        with runner.collector_tuned((1000, 5, 5)):
            raise RuntimeError('a node raised')
    assert gc.get_threshold() == before and gc.get_freeze_count() == 0
