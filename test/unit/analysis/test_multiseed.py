"""analysis.multiseed: synthetic results/<test>/seeds/seed<N>/metrics.json trees -> summary.md,
summary.json, box plots, the sensitivity table; and the summarise_seeds command line."""
import json
import os
import subprocess
import sys

import pytest

from analysis import multiseed, stats
from unit import REPO


def fake_metrics(conflicts, wrong, verified=True, mission_time=500.0, seed_metrics=True, trust_bytes=53.0,
                 vol=0.1, nn_idle=4.0, nn_busy=9.0):
    """The parts of a pipeline metrics.json (schema 2) that multiseed reads."""
    m = {
        'schema': 2,
        'config': {'min_dist': 7.0, 'max_dist': 20.0, 'max_bps': 1000.0},
        'verdict': {'text': 'MISSION VERIFIED' if verified else 'MISSION NOT VERIFIED', 'verified': verified,
                    'time': mission_time},
        'verdict_mission_time': mission_time if verified else None,
        'conflicts': {'count': conflicts, 'wrong_winners': wrong},
        'completions': {'duplicated_tasks': [101, 102][:wrong % 3], 'last_at_base': {'t': mission_time}},
        'state_delivery': {'inside': {'lost_share': 0.0, 'latency_median': 0.01},
                           'band': {'lost_share': 0.3, 'latency_median': 2.5},
                           'beyond': {'lost_share': None, 'latency_median': None}},
        'packets': {'duration': 100.0,
                    'types': {'State': {'mean_bytes': 80.0, 'bps_per_link': 640.0},
                              'Trust': {'mean_bytes': trust_bytes, 'bps_per_link': 8 * trust_bytes * 0.5,
                                        'offered_msgs': 600, 'offered_bytes': 600 * 40, 'links': 12}}},
        'trust_bps_per_agent': 8 * trust_bytes * 0.5,
    }
    if seed_metrics:
        m['seed_metrics'] = {
            'pagerank_volatility': {'mean': vol / 4, 'relative': vol},
            'trust_volatility': {'mean': vol / 2},
            'pagerank_convergence': {'per_agent': {'BASE': {}, 'robot1': {}}, 'all_first_within': 40.0,
                                     'share_within_mean': 0.8},
            'pagerank_spread': {'relative_spread': 0.01},
            'nearest_neighbour': {'idle_median': nn_idle, 'busy_median': nn_busy, 'idle_share': 0.4},
            'task_execution': {'median': 9.0, 'round_period': 20.0},
        }
    return m


THESIS_LIKE = {'test1': (3, 0), 'test2': (9, 4), 'test3': (1, 1), 'test4': (6, 3)}


def write_tree(root, per_test, seeds=8, **kw):
    """results/<test>/seeds/seed<N>/metrics.json with conflicts near ``per_test[test][0]``."""
    for t, (c, w) in per_test.items():
        for s in range(seeds):
            d = os.path.join(str(root), t, 'seeds', 'seed%d' % s)
            os.makedirs(d, exist_ok=True)
            m = fake_metrics(max(0, c + (s % 3) - 1), max(0, w + (s % 2) - (s % 3 == 0)),
                             verified=s != 5, mission_time=400.0 + 10 * s, **kw)
            with open(os.path.join(d, 'metrics.json'), 'w') as f:
                json.dump(m, f)


def test_values_of_one_seed():
    v = multiseed.values(fake_metrics(7, 2, mission_time=321.0), fake_metrics(7, 2)['seed_metrics'])
    assert v['conflicts'] == 7 and v['wrong_winners'] == 2 and v['verified'] == 1.0
    assert v['mission_time'] == 321.0 and v['duplicate_tasks'] == 2
    assert v['state_lost_band'] == 0.3 and v['state_latency_inside'] == 0.01
    assert v['packet_bytes_Trust'] == 53.0 and v['trust_bps_per_link'] == 212.0
    assert v['pagerank_volatility_relative'] == 0.1 and v['pagerank_all_converged'] == 1.0
    assert v['nn_idle'] == 4.0 and v['exec_median'] == 9.0 and v['round_period'] == 20.0
    assert v['packet_bytes_Bidd'] is None      # absent type
    assert v['trust_hz_per_link'] == 0.5 and v['trust_offered_bytes'] == 40.0


def test_unverified_seed_has_no_mission_time_and_missing_seed_metrics_give_none():
    v = multiseed.values(fake_metrics(1, 0, verified=False), None)
    assert v['verified'] == 0.0 and v['mission_time'] is None
    assert v['pagerank_volatility'] is None and v['pagerank_all_converged'] is None
    # a seed whose agents never all converged counts as 0, not as missing
    sm = fake_metrics(1, 0)['seed_metrics']
    sm['pagerank_convergence']['all_first_within'] = None
    assert multiseed.values(fake_metrics(1, 0), sm)['pagerank_all_converged'] == 0.0


def test_load_sorts_seeds_numerically_and_skips_what_is_not_a_seed(tmp_path):
    folder = tmp_path / 'test2' / 'seeds'
    for s in (10, 2, 0):
        (folder / ('seed%d' % s)).mkdir(parents=True)
        (folder / ('seed%d' % s) / 'metrics.json').write_text(json.dumps(fake_metrics(s, 0)))
    (folder / 'seedx').mkdir()
    (folder / 'seed3').mkdir()                       # no metrics.json (the run failed)
    (folder / 'seed4').mkdir()
    (folder / 'seed4' / 'metrics.json').write_text('{not json')
    tree = multiseed.load(str(tmp_path), tests=('test2', 'test3'), from_bags=False)
    assert list(tree['test2']) == [0, 2, 10] and tree['test3'] == {}
    assert tree['test2'][10]['metrics']['conflicts']['count'] == 10
    assert tree['test2'][0]['seed_metrics_source'] == 'metrics.json'


def test_summary_files(tmp_path):
    write_tree(tmp_path, THESIS_LIKE)
    res = multiseed.summarise(str(tmp_path), from_bags=False)
    md = open(res['md']).read()
    assert res['md'] == os.path.join(str(tmp_path), 'summary.md')
    # every claim row is in the table, with its verdict
    for i, r in enumerate(res['claims']):
        assert ('| %d | %s |' % (i + 1, r['section'])) in md
    assert md.count('**reproduced**') + md.count('**not reproduced**') + md.count('**not comparable**') == len(res['claims'])
    for t in ('Test 1', 'Test 2', 'Test 3', 'Test 4'):
        assert '## %s' % t in md
    assert 'formats differ' in md
    # Test 2's conflicts row: median, mean, interval over the 8 seeds, the thesis's 9
    conflicts2 = [max(0, 9 + (s % 3) - 1) for s in range(8)]
    d = stats.describe(conflicts2)
    row = [ln for ln in md.split('## Test 2')[1].splitlines() if ln.startswith('| conflicts')][0]
    cells = [c.strip() for c in row.strip('|').split('|')]
    assert cells[1:] == ['8', '%g' % d['median'], '%g' % d['mean'], '%g - %g' % tuple(d['ci']), '9']
    doc = json.load(open(res['json']))
    assert sorted(doc['tests']['test2']['seeds']) == [str(s) for s in range(8)]
    assert [doc['tests']['test2']['seeds'][str(s)]['values']['conflicts'] for s in range(8)] == conflicts2
    assert doc['tests']['test2']['seeds']['3']['metrics']['conflicts']['count'] == conflicts2[3]
    assert doc['tests']['test2']['summary']['conflicts']['median'] == d['median']
    assert doc['stats']['resamples'] == stats.RESAMPLES and len(doc['claims']) == len(res['claims'])
    for key, fname in res['figures'].items():
        with open(os.path.join(str(tmp_path), fname), 'rb') as f:
            assert f.read(8) == b'\x89PNG\r\n\x1a\n', key
        assert '](%s)' % fname in md
    # share verified: 7 of 8 seeds (seed 5 failed)
    assert doc['tests']['test1']['summary']['verified']['mean'] == pytest.approx(7 / 8)


def test_claims_from_the_tree(tmp_path):
    write_tree(tmp_path, THESIS_LIKE)
    res = multiseed.summarise(str(tmp_path), from_bags=False)
    rows = {r['id']: r for r in res['claims']}
    # conflicts centred on the thesis's numbers: reproduced; Test 3 below Test 2: reproduced
    for t in ('test1', 'test2', 'test3', 'test4'):
        assert rows['conflicts_' + t]['verdict'] == 'reproduced', t
    assert rows['t3_fewer_conflicts']['verdict'] == 'reproduced'
    assert rows['clump_idle']['verdict'] == 'reproduced'
    # the channel slopes come from the seeds' configuration (all Test 2's in this tree)
    assert 'Test 4: 76.9' in rows['t4_steepest']['ours']


def test_tests_without_seeds_are_said(tmp_path):
    write_tree(tmp_path, {'test2': (9, 4)}, seeds=3, seed_metrics=False)
    res = multiseed.summarise(str(tmp_path), from_bags=False)
    md = open(res['md']).read()
    assert '_No seeds (results/test1/seeds/seed*/metrics.json)._' in md
    assert 'Seeds without seed metrics' in md and ': 0, 1, 2._' in md
    assert res['seeds'] == {'test1': [], 'test2': [0, 1, 2], 'test3': [], 'test4': []}


def test_box_figure_marks_the_thesis(tmp_path):
    smp = {'test1': {'conflicts': [1, 2, 3]}, 'test2': {'conflicts': [8, None, 9]}}
    drawn = multiseed.box_figure(smp, 'conflicts', 'conflicts', str(tmp_path / 'c.png'))
    assert drawn['test1'] == ([1.0, 2.0, 3.0], 3) and drawn['test2'] == ([8.0, 9.0], 9)
    assert drawn['test3'] == ([], 1)
    drawn = multiseed.box_figure(smp, 'mission_time', 's', str(tmp_path / 'm.png'))
    assert all(tv is None for _, tv in drawn.values())
    assert (tmp_path / 'c.png').stat().st_size > 1000


def test_sensitivity_table(tmp_path):
    for point, (c2, c4) in {'max_queue=10': (9, 6), 'max_queue=20': (9, 6), 'max_queue=40': (2, 6),
                            'reward_k=0.6': (9, 6)}.items():
        for t, c in (('test2', c2), ('test4', c4)):
            for s in range(5):
                d = tmp_path / 'sens' / point / t / ('seed%d' % s)
                d.mkdir(parents=True)
                (d / 'metrics.json').write_text(json.dumps(fake_metrics(c + s % 2, 1)))
    out = tmp_path / 'sensitivity.md'
    points = multiseed.sensitivity(str(tmp_path / 'sens'), str(out), from_bags=False)
    assert sorted(points) == [('max_queue', '10'), ('max_queue', '20'), ('max_queue', '40'), ('reward_k', '0.6')]
    md = out.read_text()
    assert '| max_queue | 20 (default) | 5/5 |' in md and '| reward_k | 0.6 | 5/5 |' in md
    # Test 2's 9 conflicts fall outside the distribution at max_queue=40 only
    row = [ln for ln in md.splitlines() if ln.startswith('| conflicts_test2 |')][0]
    assert '| no |' in row and 'not reproduced: max_queue=40' in row and 'reproduced: reward_k=0.6, max_queue=10, max_queue=20' in row
    row = [ln for ln in md.splitlines() if ln.startswith('| conflicts_test4 |')][0]
    assert '| yes (reproduced) |' in row
    assert (tmp_path / 'sensitivity.png').stat().st_size > 1000
    assert json.loads((tmp_path / 'sensitivity.json').read_text())['max_queue=40']['seeds']['test2'] == [0, 1, 2, 3, 4]


def test_sensitivity_default_folder_is_every_parameters_default(tmp_path):
    for point in ('default', 'max_loss=0.2', 'bid_period=30.0'):
        for t in ('test2', 'test4'):
            d = tmp_path / 'sens' / point / t / 'seed0'
            d.mkdir(parents=True)
            (d / 'metrics.json').write_text(json.dumps(fake_metrics(3 if point == 'default' else 7, 1)))
    points = multiseed.load_sweep(str(tmp_path / 'sens'), from_bags=False)
    assert sorted(points) == [('bid_period', '15'), ('bid_period', '30.0'), ('max_loss', '0.2'), ('max_loss', '0.5')]
    assert points[('max_loss', '0.5')]['test2'][0]['metrics']['conflicts']['count'] == 3
    md_path = tmp_path / 's.md'
    multiseed.sensitivity(str(tmp_path / 'sens'), str(md_path), from_bags=False)
    assert '| max_loss | 0.5 (default) |' in md_path.read_text()


def _cli(*args):
    return subprocess.run([sys.executable, os.path.join(REPO, 'analysis', 'summarise_seeds')] + list(args),
                          capture_output=True, text=True)


def test_command_line(tmp_path):
    write_tree(tmp_path, {'test1': (3, 0)}, seeds=2)
    p = _cli(str(tmp_path), '--no-bags')
    assert p.returncode == 0, p.stderr
    assert 'test1 2 seeds' in p.stdout and (tmp_path / 'summary.md').is_file() and (tmp_path / 'summary.json').is_file()
    p = _cli(str(tmp_path / 'nowhere'))
    assert p.returncode == 2 and 'no such results folder' in p.stderr
    p = _cli(str(tmp_path), '--tests', 'test1,test9')
    assert p.returncode == 2 and '--tests test1,test9' in p.stderr
