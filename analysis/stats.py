"""Statistics over seeds: centre, bootstrap interval, percentile of a value, rank test (numpy only).

The thesis reports one unseeded run per test; we run many seeds and compare distributions.
Every function takes a plain sequence of numbers; ``None`` and non-finite values are dropped
first (a seed that has no value for a metric, e.g. no mission time because it was not
verified), and the functions say what they return for an empty sample.

* ``bootstrap_ci``: the percentile bootstrap. ``resamples`` (default ``RESAMPLES`` = 10000)
  samples of size n are drawn with replacement from the data with ``numpy.random.default_rng
  (seed)`` (default ``SEED`` = 0, so a summary is reproducible), the statistic is computed on
  each, and the interval is the (1 - level)/2 and (1 + level)/2 quantiles of those values by the
  inverted-CDF rule (the smallest value v whose share of resamples <= v reaches the quantile;
  ``quantile``). With 20 seeds it says how far the median could move were the seeds drawn again;
  it is narrower than the truth for very small samples, as every bootstrap is.
* ``percentile_of``: where a value (the thesis's number) falls in our sample, 0..100, counting
  ties half (scipy.stats.percentileofscore's ``kind='mean'``).
* ``mann_whitney_u``: the rank-sum test as scipy.stats.mannwhitneyu computes it (its 'auto'
  method): the exact null distribution when either sample has at most 8 values and there are no
  ties; otherwise the normal approximation with the tie correction and a continuity correction
  of 0.5. U is the statistic of ``x``.
"""
import math

import numpy as np

RESAMPLES = 10000
SEED = 0
LEVEL = 0.95


def clean(values):
    """The finite numbers of ``values`` as a float array (None, NaN, inf and non-numbers dropped)."""
    out = []
    for v in values if values is not None else ():
        if isinstance(v, bool):
            v = float(v)
        try:
            f = float(v)
        except (TypeError, ValueError):
            continue
        if math.isfinite(f):
            out.append(f)
    return np.asarray(out, dtype=float)


def median(values):
    """Median of the finite values, None for none."""
    x = clean(values)
    return float(np.median(x)) if x.size else None


def mean(values):
    """Mean of the finite values, None for none."""
    x = clean(values)
    return float(np.mean(x)) if x.size else None


def quantile(sorted_values, q, weights=None):
    """Inverted-CDF quantile: the smallest v with (share of values <= v) >= q.

    ``sorted_values`` ascending; ``weights`` (same length, summing to 1) for an enumerated
    distribution, equal weights otherwise. A tolerance of 1e-12 on the cumulative share keeps
    q = k/n on the k-th value despite rounding.
    """
    v = np.asarray(sorted_values, dtype=float)
    if weights is None:
        cum = np.arange(1, v.size + 1) / v.size
    else:
        cum = np.cumsum(np.asarray(weights, dtype=float))
    i = int(np.searchsorted(cum, q - 1e-12, side='left'))
    return float(v[min(i, v.size - 1)])


_STATS = {'median': lambda a: np.median(a, axis=1), 'mean': lambda a: np.mean(a, axis=1)}


def bootstrap_distribution(values, stat='median', resamples=RESAMPLES, seed=SEED):
    """The statistic ('median' or 'mean') of ``resamples`` resamples, sorted; None for no data."""
    x = clean(values)
    if not x.size:
        return None
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(int(resamples), x.size))
    return np.sort(_STATS[stat](x[idx]))


def bootstrap_ci(values, stat='median', level=LEVEL, resamples=RESAMPLES, seed=SEED):
    """Percentile-bootstrap interval (lo, hi) of ``stat`` at ``level``; None for no data.

    One value gives (v, v): every resample is that value.
    """
    if not 0 < level < 1:
        raise ValueError('level must be in (0, 1), got %r' % (level,))
    dist = bootstrap_distribution(values, stat, resamples, seed)
    if dist is None:
        return None
    a = (1.0 - level) / 2.0
    return quantile(dist, a), quantile(dist, 1.0 - a)


def describe(values, stat='median', level=LEVEL, resamples=RESAMPLES, seed=SEED):
    """{'n', 'median', 'mean', 'ci' [lo, hi] (of ``stat``), 'min', 'max'}; None entries for no data."""
    x = clean(values)
    ci = bootstrap_ci(x, stat, level, resamples, seed)
    return {'n': int(x.size), 'median': median(x), 'mean': mean(x),
            'ci': list(ci) if ci else None, 'ci_of': stat, 'level': level,
            'min': float(x.min()) if x.size else None, 'max': float(x.max()) if x.size else None}


def percentile_of(value, values):
    """Percentile rank of ``value`` in the sample, 0..100, ties counted half; None for no data.

    (share strictly below + share at or below) / 2 x 100: a value above every seed gives 100, one
    equal to every seed 50.
    """
    x = clean(values)
    if not x.size or value is None or not math.isfinite(float(value)):
        return None
    v = float(value)
    below = np.count_nonzero(x < v)
    at_or_below = np.count_nonzero(x <= v)
    return 50.0 * (below + at_or_below) / x.size


def _ranks(a):
    """Average ranks (1-based) of ``a``, ties sharing their mean rank; and the tie group sizes."""
    order = np.argsort(a, kind='mergesort')
    s = a[order]
    ranks = np.empty(a.size, dtype=float)
    ties = []
    i = 0
    while i < s.size:
        j = i
        while j + 1 < s.size and s[j + 1] == s[i]:
            j += 1
        ranks[order[i:j + 1]] = (i + j) / 2.0 + 1.0
        ties.append(j - i + 1)
        i = j + 1
    return ranks, np.asarray(ties, dtype=float)


def _exact_sf(u, n1, n2):
    """P(U >= u) under the null for samples of n1 and n2 values without ties.

    counts[k] = number of arrangements with U = k, by the recursion over the largest value
    (it belongs to x: U gains n2; or to y: U gains nothing).
    """
    # table[i][j] = counts for i values of x and j of y, as a list indexed by U
    prev_row = [[1] for _ in range(n2 + 1)]          # i = 0: U = 0 in one way
    for i in range(1, n1 + 1):
        row = [[1]]                                    # j = 0: U = 0 in one way
        for j in range(1, n2 + 1):
            a = prev_row[j]                            # largest is x's: U += j
            b = row[j - 1]                             # largest is y's: U += 0
            c = [0] * (i * j + 1)
            for k, v in enumerate(a):
                c[k + j] += v
            for k, v in enumerate(b):
                c[k] += v
            row.append(c)
        prev_row = row
    counts = prev_row[n2]
    total = sum(counts)
    u = int(math.ceil(u - 1e-9))
    return sum(counts[max(u, 0):]) / total


def mann_whitney_u(x, y, alternative='less'):
    """(U of x, p) of the Mann-Whitney U test, as scipy.stats.mannwhitneyu(x, y, alternative=...).

    ``alternative``: 'less' (x tends to be smaller than y), 'greater' or 'two-sided'. None, None
    if either sample is empty after ``clean``.
    """
    if alternative not in ('less', 'greater', 'two-sided'):
        raise ValueError("alternative must be 'less', 'greater' or 'two-sided', got %r" % (alternative,))
    x, y = clean(x), clean(y)
    n1, n2 = x.size, y.size
    if not n1 or not n2:
        return None, None
    ranks, ties = _ranks(np.concatenate([x, y]))
    u1 = float(ranks[:n1].sum() - n1 * (n1 + 1) / 2.0)
    u2 = n1 * n2 - u1
    if alternative == 'greater':
        u, f = u1, 1.0
    elif alternative == 'less':
        u, f = u2, 1.0
    else:
        u, f = max(u1, u2), 2.0
    has_ties = bool(np.any(ties > 1))
    if (n1 > 8 and n2 > 8) or has_ties:
        n = n1 + n2
        s = math.sqrt(n1 * n2 / 12.0 * ((n + 1) - float(np.sum(ties ** 3 - ties)) / (n * (n - 1))))
        if s == 0:          # every value equal: no evidence either way (scipy: z = -inf, p = 1)
            return u1, 1.0
        z = (u - n1 * n2 / 2.0 - 0.5) / s
        p = 0.5 * math.erfc(z / math.sqrt(2.0))
    else:
        p = _exact_sf(u, n1, n2)
    return u1, float(min(max(p * f, 0.0), 1.0))
