"""Every claim of the thesis's sections 8-9 that Tests 1-4 can check, with a verdict over seeds.

``evaluate(samples, configs)`` returns one row per claim: {'id', 'section', 'claim' (the
thesis's words), 'thesis' (its value), 'test' (which of our tests and which statistic), 'ours'
(our number), 'verdict' (``REPRODUCED``, ``NOT_REPRODUCED`` or ``NOT_COMPARABLE``), 'why'}.
``samples``: {test: {metric: [one value per seed]}} with the metric names of
``analysis.multiseed.METRICS`` (None for a seed without the value); ``configs``: {test:
(min_dist, max_dist, max_bps)}, the thesis's table by default.

The decision rules (constants below; the summary prints them):

* **A thesis number in our distribution** (conflicts, wrong winners per test): reproduced when
  its percentile rank among our seeds (``stats.percentile_of``, ties half) lies within the
  central ``CENTRAL`` range (2.5-97.5): a single run of ours could plausibly have given it.
* **An ordering between tests** (Test 3 fewer conflicts than Test 2, Test 4 more chaotic):
  one-sided Mann-Whitney U over the seeds, reproduced when p < ``ALPHA`` (0.05).
* **"Similar"** (Tests 2 and 3 in PageRank): two-sided Mann-Whitney U on each named metric;
  reproduced when none differs at ``ALPHA``. With 20 seeds this means no difference large enough
  to detect, not proof of equality; the row says so.
* **"No significant improvement"**: one-sided U in the improving direction, reproduced when
  p >= ``ALPHA``.
* **A level** ("the same value", "minor", "slower than"): the bootstrap interval of the median
  over seeds against a stated threshold.
* **Not comparable**: the thesis's own numbers contradict the statement, the quantity is a
  property of a wire format we do not share, or the tests do not vary what the claim is about.
  A claim whose tests have no seeds is not comparable too, and says which are missing.

Figures are the thesis's evidence for the PageRank claims (figures 7-11, no data in the text);
the statistics here are our reading of the words next to them.
"""
import math

from analysis import stats
from analysis.report import (THESIS_CHANNEL, THESIS_CONFLICTS, THESIS_PACKET_BYTES,
                             THESIS_TRUST_BPS, THESIS_WRONG_WINNERS, fmt)

REPRODUCED = 'reproduced'
NOT_REPRODUCED = 'not reproduced'
NOT_COMPARABLE = 'not comparable'

ALPHA = 0.05                 # rank tests
CENTRAL = (2.5, 97.5)        # percentile range that counts as "inside our distribution"
SPREAD_MAX = 0.05            # robots' steady-state PageRanks within 5 % of their mean: "the same value"
CONVERGED_SHARE = 0.9        # share of seeds in which every agent came within 1 % of the centralised
MINOR_MAX = 0.05             # 10 s PageRank change below 5 % of an even share 1/N: "minor"
RATE_TOLERANCE = 0.1         # Trust bps within 10 % of 8 x size x 0.5 Hz
TRUST_HZ = 0.5               # the thesis's Trust publishing rate (8.5)
TESTS = ('test1', 'test2', 'test3', 'test4')


def _name(test):
    return 'Test %s' % test[-1]


def _values(samples, test, metric):
    return list(stats.clean((samples.get(test) or {}).get(metric) or []))


def _p(p):
    return 'p < 0.0001' if p < 1e-4 else 'p = ' + fmt(p, 4)


def _v(v, digits=3):
    """A number for the text: small values keep two significant digits."""
    if v is not None and v != 0 and abs(v) < 10 ** -(digits - 1):
        return '%.2g' % v
    return fmt(v, digits)


def _summary(values, digits=3, unit=''):
    """'median M [lo, hi] unit, n seeds' ([lo, hi]: the 95 % bootstrap interval of the median)."""
    d = stats.describe(values)
    if not d['n']:
        return 'no seeds'
    return 'median %s [%s, %s]%s, %d seed%s' % (_v(d['median'], digits), _v(d['ci'][0], digits),
                                              _v(d['ci'][1], digits), ' ' + unit if unit else '',
                                              d['n'], '' if d['n'] == 1 else 's')


def _row(cid, section, claim, thesis, test, ours, verdict, why):
    return {'id': cid, 'section': section, 'claim': claim, 'thesis': thesis, 'test': test,
            'ours': ours, 'verdict': verdict, 'why': why}


def _missing(samples, tests, metric):
    """Tests among ``tests`` without a single value of ``metric``."""
    return [t for t in tests if not _values(samples, t, metric)]


def _no_data(cid, section, claim, thesis, test, missing, metric):
    return _row(cid, section, claim, thesis, test, DASH_TEXT, NOT_COMPARABLE,
                'no value of %s in %s' % (metric, ', '.join(_name(t) for t in missing)))


DASH_TEXT = '—'


# ---------------------------------------------------------------------------- rule helpers

def in_distribution(cid, section, claim, thesis_value, samples, test, metric, label):
    """The thesis's number against our seeds' distribution: its percentile rank."""
    vals = _values(samples, test, metric)
    testtxt = '%s: %s over seeds; percentile of the thesis\'s value' % (_name(test), label)
    if not vals:
        return _no_data(cid, section, claim, fmt(thesis_value), testtxt, [test], metric)
    pct = stats.percentile_of(thesis_value, vals)
    ours = '%s; range %s-%s; thesis at percentile %s' % (
        _summary(vals), fmt(min(vals)), fmt(max(vals)), fmt(pct, 1))
    inside = CENTRAL[0] <= pct <= CENTRAL[1]
    why = ('%s lies within the central %s-%s %% of our seeds' if inside else
           '%s lies outside the central %s-%s %% of our seeds') % (
        fmt(thesis_value), fmt(CENTRAL[0]), fmt(CENTRAL[1]))
    return _row(cid, section, claim, fmt(thesis_value), testtxt, ours,
                REPRODUCED if inside else NOT_REPRODUCED, why)


def _rank_test(samples, lower, higher, metric):
    """(p of a one-sided Mann-Whitney U that ``lower`` < ``higher``, the 'ours' text)."""
    x, y = _values(samples, lower, metric), _values(samples, higher, metric)
    u, p = stats.mann_whitney_u(x, y, alternative='less')
    ours = '%s: %s; %s: %s; U = %s, %s' % (_name(lower), _summary(x), _name(higher), _summary(y),
                                             fmt(u, 1), _p(p))
    return p, ours


def ordered(cid, section, claim, thesis, samples, lower, higher, metric, label):
    """One-sided rank test: ``lower``'s seeds tend to have less ``metric`` than ``higher``'s."""
    testtxt = '%s < %s in %s: one-sided Mann-Whitney U over seeds' % (_name(lower), _name(higher), label)
    missing = _missing(samples, (lower, higher), metric)
    if missing:
        return _no_data(cid, section, claim, thesis, testtxt, missing, metric)
    p, ours = _rank_test(samples, lower, higher, metric)
    if p < ALPHA:
        return _row(cid, section, claim, thesis, testtxt, ours, REPRODUCED,
                    '%s < %s' % (_p(p), fmt(ALPHA)))
    return _row(cid, section, claim, thesis, testtxt, ours, NOT_REPRODUCED,
                '%s >= %s: no evidence of lower %s in %s than in %s'
                % (_p(p), fmt(ALPHA), label, _name(lower), _name(higher)))


def not_improved(cid, section, claim, thesis, samples, better, worse, metric, label):
    """'No significant improvement': reproduced unless ``better`` is significantly lower."""
    testtxt = ('%s < %s in %s: one-sided Mann-Whitney U; reproduced when not significant'
               % (_name(better), _name(worse), label))
    missing = _missing(samples, (better, worse), metric)
    if missing:
        return _no_data(cid, section, claim, thesis, testtxt, missing, metric)
    p, ours = _rank_test(samples, better, worse, metric)
    if p >= ALPHA:
        return _row(cid, section, claim, thesis, testtxt, ours, REPRODUCED,
                    '%s >= %s: no significant improvement in %s' % (_p(p), fmt(ALPHA), _name(better)))
    return _row(cid, section, claim, thesis, testtxt, ours, NOT_REPRODUCED,
                '%s < %s: %s is significantly lower in %s' % (_p(p), fmt(ALPHA), label, _name(better)))


def similar(cid, section, claim, thesis, samples, a, b, metrics_labels):
    """Two-sided rank test on each metric; reproduced when none differs."""
    testtxt = '%s vs %s in %s: two-sided Mann-Whitney U each' % (
        _name(a), _name(b), ', '.join(l for _, l in metrics_labels))
    parts, differ = [], []
    for metric, label in metrics_labels:
        missing = _missing(samples, (a, b), metric)
        if missing:
            return _no_data(cid, section, claim, thesis, testtxt, missing, metric)
        x, y = _values(samples, a, metric), _values(samples, b, metric)
        _, p = stats.mann_whitney_u(x, y, alternative='two-sided')
        parts.append('%s: %s vs %s, %s' % (label, _summary(x), _summary(y), _p(p)))
        if p < ALPHA:
            differ.append(label)
    ours = '; '.join(parts)
    if differ:
        return _row(cid, section, claim, thesis, testtxt, ours, NOT_REPRODUCED,
                    '%s differ%s at p < %s' % (', '.join(differ), 's' if len(differ) == 1 else '', fmt(ALPHA)))
    return _row(cid, section, claim, thesis, testtxt, ours, REPRODUCED,
                'no difference detectable at p < %s with these seeds (not a proof of equality)' % fmt(ALPHA))


def below(cid, section, claim, thesis, samples, tests, metric, label, limit, limit_text):
    """The bootstrap interval of the median (seeds of ``tests`` pooled) lies below ``limit``."""
    testtxt = '%s: %s, 95 %% bootstrap interval of the median < %s' % (
        ', '.join(_name(t) for t in tests), label, limit_text)
    vals = [v for t in tests for v in _values(samples, t, metric)]
    if not vals:
        return _no_data(cid, section, claim, thesis, testtxt, list(tests), metric)
    d = stats.describe(vals)
    ours = _summary(vals)
    if limit is None:
        return _row(cid, section, claim, thesis, testtxt, ours, NOT_COMPARABLE, 'no %s to compare with' % limit_text)
    if d['ci'][1] < limit:
        return _row(cid, section, claim, thesis, testtxt, ours, REPRODUCED,
                    'upper end %s < %s' % (fmt(d['ci'][1]), fmt(limit)))
    return _row(cid, section, claim, thesis, testtxt, ours, NOT_REPRODUCED,
                'upper end %s >= %s' % (fmt(d['ci'][1]), fmt(limit)))


# ---------------------------------------------------------------------------- the claims

def _t1_same_value(samples):
    claim = '"Pagerank converges to the same value for all AUVs"'
    return below('t1_same_value', '8.1', claim + ' (the same value)', 'figure 7', samples, ('test1',),
                 'pagerank_robot_spread', 'robots\' relative PageRank spread over the 2nd half',
                 SPREAD_MAX, '%s (the robots within %d %% of their mean)' % (fmt(SPREAD_MAX), SPREAD_MAX * 100))


def _t1_converges(samples):
    cid, claim = 't1_converges', '"Pagerank converges ..." (every agent to the centralised PageRank of the same trust tables)'
    testtxt = ('Test 1: share of seeds in which every agent\'s own PageRank came within 1 %% of the '
               'centralised one; >= %s' % fmt(CONVERGED_SHARE))
    flags = _values(samples, 'test1', 'pagerank_all_converged')
    if not flags:
        return _no_data(cid, '8.1', claim, 'figure 7', testtxt, ['test1'], 'pagerank_all_converged')
    done = _values(samples, 'test1', 'pagerank_convergence_time')
    share = sum(flags) / len(flags)
    ours = '%d of %d seeds; time until every agent was within: %s' % (sum(flags), len(flags), _summary(done, unit='s'))
    share_vals = _values(samples, 'test1', 'pagerank_share_within')
    if share_vals:
        ours += '; share of samples within 1 %% after: %s' % _summary(share_vals)
    ok = share >= CONVERGED_SHARE
    return _row(cid, '8.1', claim, 'figure 7', testtxt, ours, REPRODUCED if ok else NOT_REPRODUCED,
                'every agent converged in a share %s of the seeds, %s %s'
                % (fmt(share), '>=' if ok else '<', fmt(CONVERGED_SHARE)))


def _t1_minor(samples):
    cid = 't1_minor'
    claim = '"minor disturbances due to race conditions take place during steady state"'
    testtxt = ('Test 1: PageRank volatility (mean |change| per 10 s from 60 s) / (1/N); '
               'disturbances present (median > 0) and minor (interval < %s)' % fmt(MINOR_MAX))
    vals = _values(samples, 'test1', 'pagerank_volatility_relative')
    if not vals:
        return _no_data(cid, '8.1', claim, 'figure 7', testtxt, ['test1'], 'pagerank_volatility_relative')
    d = stats.describe(vals)
    ours = _summary(vals)
    if d['median'] <= 0:
        return _row(cid, '8.1', claim, 'figure 7', testtxt, ours, NOT_REPRODUCED,
                    'no disturbances at all: the batch runs on exact sim time, without the load of '
                    'other programs the thesis blames (9.1)')
    if d['ci'][1] < MINOR_MAX:
        return _row(cid, '8.1', claim, 'figure 7', testtxt, ours, REPRODUCED,
                    'present and below %s of an even share' % fmt(MINOR_MAX))
    return _row(cid, '8.1', claim, 'figure 7', testtxt, ours, NOT_REPRODUCED,
                'upper end %s >= %s: not minor' % (fmt(d['ci'][1]), fmt(MINOR_MAX)))


def _t4_steepest(configs):
    cid = 't4_steepest'
    claim = '"Test 4 which had the steepest decrease of bandwidth"'
    slopes = {}
    for t in ('test2', 'test3', 'test4'):
        lo, hi, bps = configs.get(t, (None, None, None))
        try:
            slopes[t] = float(bps) / (float(hi) - float(lo))
        except (TypeError, ValueError, ZeroDivisionError):
            slopes[t] = None
    ours = '; '.join('%s: %s bit/s per m' % (_name(t), fmt(s, 1)) for t, s in slopes.items())
    testtxt = 'channel tables: max_bps / (max_dist - min_dist)'
    known = {t: s for t, s in slopes.items() if s is not None and math.isfinite(s)}
    if 'test4' in known and len(known) > 1 and known['test4'] >= max(known.values()):
        return _row(cid, '8.3', claim, 'table of tests', testtxt, ours, REPRODUCED,
                    'Test 4 has the steepest fall')
    return _row(cid, '8.3', claim, 'table of tests', testtxt, ours, NOT_COMPARABLE,
                'the thesis\'s own table contradicts it: Test 4 falls least steeply; it is the test '
                'without an unlimited zone (min_dist 0), which our Test 4 keeps')


def _packet_sizes(samples):
    cid = 'packet_sizes'
    claim = '"the following size of packets" (8.5)'
    thesis = ', '.join('%s %d B' % (n, b) for n, b in THESIS_PACKET_BYTES.items())
    parts = []
    for n in THESIS_PACKET_BYTES:
        vals = [v for t in TESTS for v in _values(samples, t, 'packet_bytes_' + n)]
        parts.append('%s %s B' % (n, fmt(stats.median(vals), 1)))
    return _row(cid, '8.5', claim, thesis, 'Tests 1-4 pooled: delivered bytes / messages per type',
                '; '.join(parts), NOT_COMPARABLE,
                'the wire formats differ (ours: ROS serialisation with agents named by string, '
                'TaskStatus with authority and bid); see the packet table')


def _trust_bps(samples):
    cid = 'trust_bps'
    claim = '"With a publishing frequency of 1/2Hz for Trust it uses 120bps on average"'
    hz = [v for t in TESTS for v in _values(samples, t, 'trust_hz_per_link')]
    bps = [v for t in TESTS for v in _values(samples, t, 'trust_bps_per_link')]
    size = [v for t in TESTS for v in _values(samples, t, 'trust_offered_bytes')]
    testtxt = ('Tests 1-4 pooled: Trust messages offered per link per second, within %d %% of %s Hz; '
               'bps per link = 8 x size x rate (the thesis: 8 x 30 B x 0.5 Hz = 120)'
               % (RATE_TOLERANCE * 100, fmt(TRUST_HZ)))
    thesis = fmt(THESIS_TRUST_BPS, 0) + ' bps at 0.5 Hz'
    if not hz:
        return _no_data(cid, '8.5', claim, thesis, testtxt, list(TESTS), 'trust_hz_per_link')
    rate = stats.median(hz)
    ours = 'rate %s; bps per link %s; offered size %s' % (_summary(hz, 3, 'Hz'), _summary(bps, 1), _summary(size, 1, 'B'))
    if abs(rate - TRUST_HZ) <= RATE_TOLERANCE * TRUST_HZ:
        return _row(cid, '8.5', claim, thesis, testtxt, ours, REPRODUCED,
                    'the 0.5 Hz rate holds (%s Hz); the absolute 120 bps is not comparable because our Trust '
                    'packet is larger (wire formats differ)' % fmt(rate, 3))
    return _row(cid, '8.5', claim, thesis, testtxt, ours, NOT_REPRODUCED,
                'our Trust rate %s Hz is not 0.5 Hz' % fmt(rate, 3))


def _auction_slower(samples):
    cid = 'auction_slower'
    claim = ('"the auctioning procedure ... became unexpectedly slower than the execution-rate of '
             'tasks"')
    period = stats.median([v for t in TESTS for v in _values(samples, t, 'round_period')])
    row = below(cid, '9.3', claim, 'words', samples, TESTS, 'exec_median',
                'median time a task took [s] (from its assignment, or the robot\'s previous completion '
                'if later, to its completion)', period,
                'one auction round (%s s)' % fmt(period))
    idle = [v for t in TESTS for v in _values(samples, t, 'idle_share')]
    if idle and row['ours'] != DASH_TEXT:
        row['ours'] += '; share of the mission robots were idle: %s' % _summary(idle, 2)
    return row


def _clump(samples):
    cid = 'clump_idle'
    claim = ('"having an agent immediately entering swarm-mode when it has no assigned task created a '
             'tendency for having the robots unnecessary stick together"')
    testtxt = ('Tests 1-4 pooled: per-seed median nearest-neighbour distance while idle < while busy; '
               'one-sided Mann-Whitney U')
    idle = [v for t in TESTS for v in _values(samples, t, 'nn_idle')]
    busy = [v for t in TESTS for v in _values(samples, t, 'nn_busy')]
    if not idle or not busy:
        return _no_data(cid, '9.3', claim, 'words', testtxt, list(TESTS), 'nn_idle' if not idle else 'nn_busy')
    u, p = stats.mann_whitney_u(idle, busy, alternative='less')
    ours = 'idle %s; busy %s; U = %s, %s' % (_summary(idle, 2, 'm'), _summary(busy, 2, 'm'), fmt(u, 1), _p(p))
    if p < ALPHA:
        return _row(cid, '9.3', claim, 'words', testtxt, ours, REPRODUCED,
                    'idle robots are closer together (%s)' % _p(p))
    return _row(cid, '9.3', claim, 'words', testtxt, ours, NOT_REPRODUCED,
                '%s >= %s' % (_p(p), fmt(ALPHA)))


def evaluate(samples, configs=None):
    """Every claim row (see the module docstring), in the thesis's order."""
    configs = dict(THESIS_CHANNEL, **(configs or {}))
    rows = [_t1_same_value(samples), _t1_converges(samples), _t1_minor(samples)]
    rows.append(ordered('t3_fewer_conflicts', '8.2',
                        '"only one conflict took place in test three as compared to nine conflicts in test 2"',
                        '1 vs 9', samples, 'test3', 'test2', 'conflicts', 'conflicts'))
    rows.append(similar('t23_similar_pagerank', '8.2', '"Test 2 and 3 yielded similar behaviour in terms of pagerank"',
                        'figures 9, 10', samples, 'test2', 'test3',
                        [('pagerank_volatility_relative', 'PageRank volatility'),
                         ('pagerank_share_within', 'share within 1 % of the centralised')]))
    rows.append(ordered('t4_chaotic_vs_t2', '8.3', '"Test 4 ... demonstrated a chaotic behaviour in terms of Pagerank"',
                        'figure 11', samples, 'test2', 'test4', 'pagerank_volatility_relative',
                        'PageRank volatility'))
    rows.append(ordered('t4_chaotic_vs_t1', '8.3', '"Test 4 ... chaotic behaviour in terms of Pagerank" (vs Test 1)',
                        'figure 11', samples, 'test1', 'test4', 'pagerank_volatility_relative',
                        'PageRank volatility'))
    rows.append(_t4_steepest(configs))
    for t in TESTS:
        rows.append(in_distribution('conflicts_' + t, '8.4', '%s: %d conflicts' % (_name(t), THESIS_CONFLICTS[t]),
                                    THESIS_CONFLICTS[t], samples, t, 'conflicts', 'conflicts'))
    for t in TESTS:
        rows.append(in_distribution('wrong_' + t, '8.4', '%s: %d wrong winners' % (_name(t), THESIS_WRONG_WINNERS[t]),
                                    THESIS_WRONG_WINNERS[t], samples, t, 'wrong_winners', 'wrong winners'))
    rows.append(_packet_sizes(samples))
    rows.append(_trust_bps(samples))
    rows.append(_row('trust_linear', '8.5', '"this number grows linearly with the number of agents"', 'words',
                     '-', DASH_TEXT, NOT_COMPARABLE, 'Tests 1-4 all run 3 AUVs; no swarm size is varied'))
    rows.append(_row('t1_delay_sensitive', '9.1',
                     '"the trust metric is highly sensitive to small changes in delay. The bumps in figure 7 are '
                     'caused by other programs running on the same computer"', 'figure 7', '-', DASH_TEXT,
                     NOT_COMPARABLE, 'the batch runs on exact sim time: no load-induced delays to respond to'))
    rows.append(ordered('t2_trust_spikes', '9.1',
                        '"Test 2 ... there were a significant amount of spikes in terms of relative trust"',
                        'words', samples, 'test1', 'test2', 'trust_volatility', 'outgoing-trust volatility'))
    rows.append(not_improved('t3_no_improvement', '9.1',
                             '"This did not have significant improvements in test 3 where available bandwidth was doubled"',
                             'words', samples, 'test3', 'test2', 'trust_volatility', 'outgoing-trust volatility'))
    rows.append(ordered('t4_trust_unstable', '9.1', '"In test 4 ... the outgoing trust is severely unstable"',
                        'figures 29-32', samples, 'test2', 'test4', 'trust_volatility', 'outgoing-trust volatility'))
    rows.append(_auction_slower(samples))
    rows.append(_clump(samples))
    return rows
