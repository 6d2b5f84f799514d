"""Trust rewards from state synchronisation (thesis 7.3.1)."""
import math

import pytest

from pagerank_trust.reward import check_k, remap, reward, state_reward

K = 0.75
BIG = 1e12  # "large": remaps to 1 - 1e-12


def test_remap_values():
    assert remap(0.0) == 0.0
    assert remap(1.0) == 0.5
    assert remap(3.0) == 0.75
    assert remap(math.inf) == 1.0


@pytest.mark.parametrize('bad', [-0.1, math.nan])
def test_remap_rejects_negative_and_nan(bad):
    with pytest.raises(ValueError, match='remap: time difference must be >= 0, got %s' % bad):
        remap(bad)


@pytest.mark.parametrize('bad', [0.5, 1.0, 0.2, 1.5, math.nan, 'x'])
def test_k_outside_open_interval_rejected_naming_k(bad):
    with pytest.raises(ValueError, match='K'):
        check_k(bad)
    with pytest.raises(ValueError, match='K'):
        reward(0.0, 0.0, bad)


def test_k_inside_interval_accepted():
    assert check_k(0.51) == 0.51
    assert check_k(0.99) == 0.99


@pytest.mark.parametrize('k', [0.6, 0.75, 0.9])
def test_four_cases_exact_corners(k):
    # The corners of the plane, with "small" = 0 s and "large" = inf.
    case1 = reward(0.0, math.inf, k)        # fresh and new
    case2 = reward(0.0, 0.0, k)             # fresh but nothing new
    case3 = reward(math.inf, math.inf, k)   # old but new to us
    case4 = reward(math.inf, 0.0, k)        # old and nothing new
    assert case1 == pytest.approx(1.0)
    assert case2 == pytest.approx(k)
    assert case3 == pytest.approx(1.0 - k)
    assert case4 == pytest.approx(0.0)
    assert case1 > case2 > case3 > case4    # thesis order


def test_four_cases_finite_small_and_large():
    small, large = 1e-9, BIG
    values = [reward(small, large, K), reward(small, small, K),
              reward(large, large, K), reward(large, small, K)]
    assert values == pytest.approx([1.0, K, 1.0 - K, 0.0], abs=1e-8)
    assert values == sorted(values, reverse=True)


def test_intermediate_hand_computed():
    # dt_now = 1 s -> 0.5, dt_old = 3 s -> 0.75: 0.25*0.75 - 0.75*0.5 + 0.75 = 0.5625
    assert reward(1.0, 3.0, K) == pytest.approx(0.5625)
    # dt_now = 3 s -> 0.75, dt_old = 1 s -> 0.5, K = 0.6: 0.4*0.5 - 0.6*0.75 + 0.6 = 0.35
    assert reward(3.0, 1.0, 0.6) == pytest.approx(0.35)
    # nothing known before: dt_old = inf -> 1; dt_now = 1 s: 0.25 - 0.375 + 0.75 = 0.625
    assert reward(1.0, math.inf, K) == pytest.approx(0.625)


def test_not_newer_scored_as_dt_old_zero():
    # Same or older stamp than known teaches nothing: equals dt_old = 0.
    assert reward(1.0, 0.0, K) == pytest.approx(K * (1 - 0.5))
    assert reward(1.0, -5.0, K) == reward(1.0, 0.0, K)


def test_future_stamp_counts_as_fresh():
    assert reward(-2.0, 3.0, K) == reward(0.0, 3.0, K)


def test_nan_rejected():
    with pytest.raises(ValueError, match=r'reward: time differences must not be NaN \(dt_now=nan, dt_old=1.0\)'):
        reward(math.nan, 1.0, K)
    with pytest.raises(ValueError, match=r'reward: time differences must not be NaN \(dt_now=1.0, dt_old=nan\)'):
        reward(1.0, math.nan, K)


def test_monotone_fresher_and_newer_is_better():
    assert reward(0.5, 2.0, K) > reward(1.0, 2.0, K)
    assert reward(1.0, 4.0, K) > reward(1.0, 2.0, K)


def test_state_reward_from_stamps():
    # stamp 9, now 10 (dt_now 1 s), known 6 (dt_old 3 s)
    assert state_reward(9.0, 6.0, 10.0, K) == pytest.approx(0.5625)
    # unknown before -> dt_old inf
    assert state_reward(9.0, None, 10.0, K) == pytest.approx(0.625)
    # older than known -> dt_old 0
    assert state_reward(5.0, 6.0, 10.0, K) == pytest.approx(reward(5.0, 0.0, K))
