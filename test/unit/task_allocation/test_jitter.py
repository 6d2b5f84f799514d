"""Jittered send periods (task_allocation.jitter), used by taskfeed, auction and authority."""
import pytest

from swarm_runtime.params import ParamError
from task_allocation.jitter import Jitter


def test_gaps_stay_in_range_keep_the_mean_and_repeat_per_key():
    j = Jitter(2.0, 0.5, 'seed0/robot1/authority')
    gaps = [j.next_delay() for _ in range(5000)]
    assert all(1.0 <= g <= 3.0 for g in gaps)
    assert sum(gaps) / len(gaps) == pytest.approx(2.0, rel=0.02)
    assert len({round(g, 6) for g in gaps}) > 4000           # not in lock-step
    again = Jitter(2.0, 0.5, 'seed0/robot1/authority')
    assert [again.next_delay() for _ in range(5)] == gaps[:5]
    other = Jitter(2.0, 0.5, 'seed0/robot2/authority')
    assert [other.next_delay() for _ in range(5)] != gaps[:5]


def test_no_jitter_is_the_plain_period():
    assert {Jitter(0.5, 0.0).next_delay() for _ in range(10)} == {0.5}


@pytest.mark.parametrize('period, jitter, message', [
    (0.0, 0.5, r'period: invalid value 0\.0 \(must be > 0\.0\)'), (-1.0, 0.5, r'period: invalid value -1\.0 \(must be > 0\.0\)'),
    (1.0, 1.0, r'jitter: invalid value 1\.0 \(must be < 1\.0\)'), (1.0, -0.1, r'jitter: invalid value -0\.1 \(must be >= 0\.0\)')])
def test_bad_values(period, jitter, message):
    with pytest.raises(ParamError, match='^parameter ' + message):
        Jitter(period, jitter)
