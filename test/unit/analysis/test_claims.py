"""analysis.claims: each verdict branch of each rule on synthetic per-seed samples."""
import math

import pytest

from analysis import claims

R, NR, NC = claims.REPRODUCED, claims.NOT_REPRODUCED, claims.NOT_COMPARABLE


def by_id(rows):
    return {r['id']: r for r in rows}


def sample(**tests):
    """sample(test2={'conflicts': [...]}, ...)."""
    return {t: dict(v) for t, v in tests.items()}


def test_every_row_has_the_fields_and_a_known_verdict_even_without_data():
    rows = claims.evaluate({})
    assert len(rows) == len({r['id'] for r in rows})
    for r in rows:
        assert set(r) == {'id', 'section', 'claim', 'thesis', 'test', 'ours', 'verdict', 'why'}
        assert r['verdict'] in (R, NR, NC) and r['why']
    ids = by_id(rows)
    # with no seeds every data claim is not comparable, naming the missing test
    assert ids['conflicts_test2']['verdict'] == NC and 'Test 2' in ids['conflicts_test2']['why']
    assert ids['t3_fewer_conflicts']['verdict'] == NC


# ---------------------------------------------------------------------------- in distribution

def test_thesis_number_inside_our_distribution():
    rows = by_id(claims.evaluate(sample(test2={'conflicts': [5, 7, 8, 9, 9, 10, 12, 14]})))
    r = rows['conflicts_test2']
    assert r['verdict'] == R and 'percentile 50' in r['ours']     # 3 below, 2 equal of 8: (3 + 5) / 2 / 8


def test_thesis_number_above_every_seed_is_not_reproduced():
    rows = by_id(claims.evaluate(sample(test2={'conflicts': [0, 1, 1, 2, 0, 3]})))
    r = rows['conflicts_test2']
    assert r['verdict'] == NR and 'percentile 100' in r['ours'] and 'outside' in r['why']


def test_thesis_zero_wrong_winners_equal_to_all_seeds_is_reproduced():
    # every seed 0, the thesis 0: percentile 50, inside
    rows = by_id(claims.evaluate(sample(test1={'wrong_winners': [0] * 20})))
    assert rows['wrong_test1']['verdict'] == R


def test_thesis_number_at_the_edge_of_the_central_range():
    # the thesis's 1 equals the lowest of 20 seeds: (0 + 1) / 2 / 20 = 2.5 %: still inside
    rows = by_id(claims.evaluate(sample(test3={'conflicts': [1] + [5] * 19})))
    assert rows['conflicts_test3']['verdict'] == R
    rows = by_id(claims.evaluate(sample(test3={'conflicts': [1] + [5] * 20})))   # 2.38 %: outside
    assert rows['conflicts_test3']['verdict'] == NR


def test_none_values_are_seeds_without_the_metric():
    rows = by_id(claims.evaluate(sample(test4={'conflicts': [None, None]})))
    assert rows['conflicts_test4']['verdict'] == NC


# ---------------------------------------------------------------------------- ordered

def test_test3_fewer_conflicts_than_test2_reproduced_and_not():
    rows = by_id(claims.evaluate(sample(test2={'conflicts': [8, 9, 10, 7, 9, 11, 8, 12, 9, 10]},
                                        test3={'conflicts': [1, 0, 2, 1, 3, 1, 0, 2, 1, 1]})))
    assert rows['t3_fewer_conflicts']['verdict'] == R and rows['t3_fewer_conflicts']['ours'].endswith('U = 0, p < 0.0001')
    rows = by_id(claims.evaluate(sample(test2={'conflicts': [1, 2, 3, 2, 1, 2]},
                                        test3={'conflicts': [2, 1, 3, 2, 2, 1]})))
    assert rows['t3_fewer_conflicts']['verdict'] == NR
    # the opposite ordering is not evidence for the claim either
    rows = by_id(claims.evaluate(sample(test2={'conflicts': [0, 1, 0, 1, 0, 1]},
                                        test3={'conflicts': [8, 9, 8, 9, 8, 9]})))
    assert rows['t3_fewer_conflicts']['verdict'] == NR


def test_test4_chaotic_needs_test2_and_test4():
    calm = [0.01, 0.02, 0.015, 0.012, 0.018, 0.011, 0.02, 0.013]
    wild = [0.3, 0.5, 0.4, 0.45, 0.35, 0.6, 0.38, 0.42]
    rows = by_id(claims.evaluate(sample(test2={'pagerank_volatility_relative': calm},
                                        test4={'pagerank_volatility_relative': wild})))
    assert rows['t4_chaotic_vs_t2']['verdict'] == R
    assert rows['t4_chaotic_vs_t1']['verdict'] == NC and 'Test 1' in rows['t4_chaotic_vs_t1']['why']
    rows = by_id(claims.evaluate(sample(test2={'pagerank_volatility_relative': wild},
                                        test4={'pagerank_volatility_relative': calm})))
    assert rows['t4_chaotic_vs_t2']['verdict'] == NR


# ---------------------------------------------------------------------------- similar, not improved

def test_similar_pagerank_in_tests_2_and_3():
    a = [0.10, 0.12, 0.11, 0.13, 0.09, 0.12, 0.10, 0.11]
    b = [0.11, 0.10, 0.12, 0.12, 0.10, 0.13, 0.09, 0.11]
    share = [0.8, 0.7, 0.75, 0.8, 0.72, 0.78, 0.74, 0.77]
    rows = by_id(claims.evaluate(sample(test2={'pagerank_volatility_relative': a, 'pagerank_share_within': share},
                                        test3={'pagerank_volatility_relative': b, 'pagerank_share_within': share})))
    assert rows['t23_similar_pagerank']['verdict'] == R
    assert 'not a proof' in rows['t23_similar_pagerank']['why']
    rows = by_id(claims.evaluate(sample(
        test2={'pagerank_volatility_relative': a, 'pagerank_share_within': share},
        test3={'pagerank_volatility_relative': [x * 5 for x in b], 'pagerank_share_within': share})))
    r = rows['t23_similar_pagerank']
    assert r['verdict'] == NR and 'PageRank volatility differs' in r['why']
    rows = by_id(claims.evaluate(sample(test2={'pagerank_volatility_relative': a},
                                        test3={'pagerank_volatility_relative': b})))
    assert rows['t23_similar_pagerank']['verdict'] == NC


def test_no_significant_improvement_in_test3():
    t2 = [0.2, 0.25, 0.22, 0.3, 0.21, 0.27, 0.24, 0.26]
    rows = by_id(claims.evaluate(sample(test2={'trust_volatility': t2},
                                        test3={'trust_volatility': [x + 0.001 for x in t2]})))
    assert rows['t3_no_improvement']['verdict'] == R
    rows = by_id(claims.evaluate(sample(test2={'trust_volatility': t2},
                                        test3={'trust_volatility': [x / 10 for x in t2]})))
    assert rows['t3_no_improvement']['verdict'] == NR


# ---------------------------------------------------------------------------- levels

def test_same_value_for_all_auvs():
    rows = by_id(claims.evaluate(sample(test1={'pagerank_robot_spread': [0.01, 0.02, 0.015, 0.01, 0.012]})))
    assert rows['t1_same_value']['verdict'] == R
    rows = by_id(claims.evaluate(sample(test1={'pagerank_robot_spread': [0.2, 0.1, 0.3, 0.25, 0.15]})))
    assert rows['t1_same_value']['verdict'] == NR


def test_converges_to_the_centralised_pagerank():
    rows = by_id(claims.evaluate(sample(test1={'pagerank_all_converged': [1.0] * 10,
                                               'pagerank_convergence_time': [40.0] * 10})))
    assert rows['t1_converges']['verdict'] == R
    rows = by_id(claims.evaluate(sample(test1={'pagerank_all_converged': [1.0] * 8 + [0.0] * 2,
                                               'pagerank_convergence_time': [40.0] * 8 + [None] * 2})))
    r = rows['t1_converges']
    assert r['verdict'] == NR and r['ours'].startswith('8 of 10 seeds')


@pytest.mark.parametrize('vals,verdict,word', [
    ([0.0] * 5, NR, 'no disturbances'),
    ([0.01, 0.02, 0.012, 0.015, 0.011], R, 'present'),
    ([0.2, 0.3, 0.25, 0.22, 0.28], NR, 'not minor'),
])
def test_minor_disturbances(vals, verdict, word):
    r = by_id(claims.evaluate(sample(test1={'pagerank_volatility_relative': vals})))['t1_minor']
    assert r['verdict'] == verdict and word in r['why']


def test_auction_slower_than_execution():
    fast = {'exec_median': [8.0, 9.0, 10.0, 7.5, 8.5], 'round_period': [20.0] * 5, 'idle_share': [0.4] * 5}
    slow = {'exec_median': [30.0, 35.0, 28.0, 40.0, 33.0], 'round_period': [20.0] * 5}
    rows = by_id(claims.evaluate(sample(test2=fast)))
    assert rows['auction_slower']['verdict'] == R and 'idle' in rows['auction_slower']['ours']
    assert by_id(claims.evaluate(sample(test2=slow)))['auction_slower']['verdict'] == NR
    assert by_id(claims.evaluate(sample(test2={'exec_median': [8.0]})))['auction_slower']['verdict'] == NC


def test_robots_clump_while_idle():
    rows = by_id(claims.evaluate(sample(test2={'nn_idle': [3.0, 3.5, 2.8, 3.2, 3.1, 2.9],
                                               'nn_busy': [9.0, 12.0, 8.5, 10.0, 11.0, 9.5]})))
    assert rows['clump_idle']['verdict'] == R
    rows = by_id(claims.evaluate(sample(test2={'nn_idle': [9.0, 12.0, 8.5, 10.0, 11.0, 9.5],
                                               'nn_busy': [3.0, 3.5, 2.8, 3.2, 3.1, 2.9]})))
    assert rows['clump_idle']['verdict'] == NR
    assert by_id(claims.evaluate(sample(test2={'nn_idle': [3.0]})))['clump_idle']['verdict'] == NC


# ---------------------------------------------------------------------------- configuration and formats

def test_steepest_decrease_contradicts_the_thesis_table():
    r = by_id(claims.evaluate({}))['t4_steepest']
    assert r['verdict'] == NC and 'contradicts' in r['why']
    assert 'Test 2: 76.9' in r['ours'] and 'Test 3: 153.8' in r['ours'] and 'Test 4: 10 ' in r['ours']
    # were Test 4 really the steepest, the claim would hold
    r = by_id(claims.evaluate({}, configs={'test4': (0, 5, 1000)}))['t4_steepest']
    assert r['verdict'] == R


def test_packet_sizes_are_not_comparable_but_listed():
    r = by_id(claims.evaluate(sample(test2={'packet_bytes_State': [80.0, 80.0], 'packet_bytes_Trust': [53.0]})))
    r = r['packet_sizes']
    assert r['verdict'] == NC and 'State 80 B' in r['ours'] and 'formats differ' in r['why']


def test_trust_rate_relation():
    ok = {'trust_hz_per_link': [0.499, 0.498, 0.5], 'trust_bps_per_link': [155.0, 152.0, 150.0],
          'trust_offered_bytes': [38.9, 38.1, 37.6]}
    r = by_id(claims.evaluate(sample(test2=ok)))['trust_bps']
    assert r['verdict'] == R and 'not comparable because our Trust packet is larger' in r['why']
    assert 'rate median 0.499' in r['ours']
    bad = dict(ok, trust_hz_per_link=[0.25, 0.26])
    assert by_id(claims.evaluate(sample(test2=bad)))['trust_bps']['verdict'] == NR
    assert by_id(claims.evaluate({}))['trust_bps']['verdict'] == NC


def test_fixed_not_comparable_rows():
    rows = by_id(claims.evaluate({}))
    assert rows['trust_linear']['verdict'] == NC and rows['t1_delay_sensitive']['verdict'] == NC


def test_infinite_values_are_left_out():
    rows = by_id(claims.evaluate(sample(test1={'conflicts': [math.inf, 3, 3]})))
    assert '2 seeds' in rows['conflicts_test1']['ours']
