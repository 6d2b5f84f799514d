"""analysis.stats: bootstrap against enumerated and normal-theory intervals, percentile rank and
the Mann-Whitney U test against scipy."""
import itertools
import math

import numpy as np
import pytest
import scipy.stats

from analysis import stats


def test_clean_drops_none_nan_inf_and_text():
    assert list(stats.clean([1, None, float('nan'), float('inf'), 'x', 2.5, True])) == [1.0, 2.5, 1.0]
    assert stats.median([]) is None and stats.mean([None]) is None
    assert stats.bootstrap_ci([None]) is None


def test_median_and_mean():
    assert stats.median([3, 1, 2, 10]) == 2.5
    assert stats.mean([3, 1, 2, 10]) == 4.0


def test_quantile_is_the_inverted_cdf():
    v = [1, 2, 3, 4]
    assert stats.quantile(v, 0.25) == 1     # share <= 1 is exactly 1/4
    assert stats.quantile(v, 0.26) == 2
    assert stats.quantile(v, 1.0) == 4
    # weighted: P(0) = 0.5, P(1) = 0.5 -> the median is 0
    assert stats.quantile([0, 1], 0.5, weights=[0.5, 0.5]) == 0


def test_bootstrap_of_the_mean_by_hand():
    """x = [0, 0, 1]: a resample's mean is k/3 with k ~ Binomial(3, 1/3):
    P = 8/27, 12/27, 6/27, 1/27 for 0, 1/3, 2/3, 1. CDF 0.296, 0.741, 0.963, 1.
    90 %: 5 % quantile 0 (0.296 >= 0.05); 95 % quantile 2/3 (0.963 >= 0.95).
    95 %: 2.5 % quantile 0; 97.5 % quantile 1 (0.963 < 0.975)."""
    lo, hi = stats.bootstrap_ci([0, 0, 1], stat='mean', level=0.90)
    assert lo == 0.0 and hi == pytest.approx(2 / 3)
    lo, hi = stats.bootstrap_ci([0, 0, 1], stat='mean', level=0.95)
    assert (lo, hi) == (0.0, 1.0)


def _enumerated(x, stat):
    """The exact bootstrap distribution: every one of the n^n ordered resamples, equally likely."""
    fn = np.median if stat == 'median' else np.mean
    vals = sorted(float(fn(r)) for r in itertools.product(x, repeat=len(x)))
    return vals


def test_bootstrap_median_equals_the_enumerated_quantiles():
    """x = [1, 2, 4, 7, 11]: the 5^5 = 3125 ordered resamples give the median's exact CDF
    1: 0.058, 2: 0.317, 4: 0.683, 7: 0.942, 11: 1. At these levels every quantile lies more than
    4 Monte Carlo standard errors from a jump, so the seeded bootstrap must hit it exactly."""
    x = [1.0, 2.0, 4.0, 7.0, 11.0]
    exact = _enumerated(x, 'median')
    cdf = {v: sum(1 for e in exact if e <= v) / len(exact) for v in set(exact)}
    assert [round(cdf[v], 5) for v in sorted(cdf)] == [0.05792, 0.31744, 0.68256, 0.94208, 1.0]
    for level, want in ((0.3, (4.0, 4.0)), (0.5, (2.0, 7.0)), (0.95, (1.0, 11.0))):
        a = (1 - level) / 2
        assert (stats.quantile(exact, a), stats.quantile(exact, 1 - a)) == want
        assert stats.bootstrap_ci(x, stat='median', level=level) == want, level


@pytest.mark.parametrize('level', [0.5, 0.8, 0.9, 0.95])
def test_bootstrap_mean_lies_within_the_enumerated_quantiles(level):
    """The mean takes many values, so the Monte Carlo quantile is bracketed by the exact quantiles
    at q -/+ 4 standard errors of an empirical share."""
    x = [1.0, 2.0, 4.0, 7.0, 11.0]
    exact = _enumerated(x, 'mean')
    lo, hi = stats.bootstrap_ci(x, stat='mean', level=level)
    for q, got in (((1 - level) / 2, lo), ((1 + level) / 2, hi)):
        m = 4 * math.sqrt(q * (1 - q) / stats.RESAMPLES)
        assert stats.quantile(exact, q - m) <= got <= stats.quantile(exact, q + m), (level, q)


def test_bootstrap_is_seeded():
    x = np.random.default_rng(3).normal(size=30)
    assert stats.bootstrap_ci(x) == stats.bootstrap_ci(x)
    assert stats.bootstrap_ci(x, seed=1) != stats.bootstrap_ci(x, seed=2)


def test_bootstrap_of_the_mean_agrees_with_normal_theory_on_a_large_sample():
    x = np.random.default_rng(7).normal(5.0, 2.0, size=2000)
    half = 1.959964 * x.std(ddof=1) / math.sqrt(x.size)
    lo, hi = stats.bootstrap_ci(x, stat='mean', resamples=4000)
    assert lo == pytest.approx(x.mean() - half, abs=0.1 * half)
    assert hi == pytest.approx(x.mean() + half, abs=0.1 * half)


def test_bootstrap_of_one_value_and_of_constants():
    assert stats.bootstrap_ci([4.0]) == (4.0, 4.0)
    assert stats.bootstrap_ci([2, 2, 2, 2]) == (2.0, 2.0)
    with pytest.raises(ValueError, match=r'level must be in \(0, 1\), got 1.0'):
        stats.bootstrap_ci([1, 2], level=1.0)


def test_describe():
    d = stats.describe([1, 2, 3, None])
    assert d['n'] == 3 and d['median'] == 2 and d['mean'] == 2 and d['min'] == 1 and d['max'] == 3
    assert d['ci'][0] <= 2 <= d['ci'][1]
    assert stats.describe([])['ci'] is None


@pytest.mark.parametrize('value', [-1, 0, 1, 2, 2.5, 3, 9, 10])
def test_percentile_of_matches_scipy_kind_mean(value):
    x = [0, 1, 1, 2, 3, 3, 3, 5, 8, 9]
    assert stats.percentile_of(value, x) == pytest.approx(scipy.stats.percentileofscore(x, value, kind='mean'))


def test_percentile_of_edges():
    assert stats.percentile_of(5, [1, 2, 3]) == 100.0
    assert stats.percentile_of(0, [1, 2, 3]) == 0.0
    assert stats.percentile_of(2, [2, 2, 2]) == 50.0
    assert stats.percentile_of(None, [1]) is None and stats.percentile_of(1, []) is None


_CASES = [
    ([1, 2, 3], [4, 5, 6, 7]),                          # exact, no ties, complete separation
    ([3, 1, 8, 5], [2, 9, 10, 7, 6]),                   # exact, mixed
    ([0.5, 4.0, 2.0, 7.0, 1.5, 3.0], [6, 8, 5.5, 9, 2.5, 10, 11]),
    ([0, 1, 1, 2, 0, 3], [2, 5, 9, 4, 3, 6, 2]),        # ties: asymptotic with tie correction
    (list(range(12)), [x + 3.5 for x in range(15)]),    # both > 8: asymptotic
    ([1, 3, 2, 0, 1, 4, 2, 2, 1, 0, 3, 1, 2, 0, 1, 2, 2, 1, 0, 3],
     [9, 7, 12, 8, 6, 10, 9, 11, 5, 9, 8, 7, 13, 6, 9, 10, 8, 7, 9, 11]),   # 20 seeds of counts
    ([5, 5, 5], [5, 5, 5, 5]),                          # all equal
]


@pytest.mark.parametrize('x,y', _CASES)
@pytest.mark.parametrize('alternative', ['less', 'greater', 'two-sided'])
def test_mann_whitney_u_matches_scipy(x, y, alternative):
    u, p = stats.mann_whitney_u(x, y, alternative=alternative)
    ref = scipy.stats.mannwhitneyu(x, y, alternative=alternative)
    assert u == pytest.approx(ref.statistic)
    assert p == pytest.approx(ref.pvalue, rel=1e-9, abs=1e-12)


def test_mann_whitney_u_direction_and_empty():
    _, p_less = stats.mann_whitney_u([1, 2, 3, 4, 5, 6, 7, 8, 9, 10], [11, 12, 13, 14, 15, 16, 17, 18, 19, 20])
    assert p_less < 0.001
    _, p_greater = stats.mann_whitney_u([11, 12, 13], [1, 2, 3], alternative='less')
    assert p_greater > 0.9
    assert stats.mann_whitney_u([], [1]) == (None, None)
    with pytest.raises(ValueError, match="alternative must be 'less', 'greater' or 'two-sided', got 'lesser'"):
        stats.mann_whitney_u([1], [2], alternative='lesser')
