"""analysis.fidelity: the queue-discipline table from hand-made summary.json files."""
import json

from analysis import fidelity


def summary(verdict, conflicts2, conflicts3):
    def seeds(vals):
        return {str(i): {'values': {'conflicts': v, 'pagerank_floor_share': 0.5}} for i, v in enumerate(vals)}
    return {'metrics': {'conflicts': {'label': 'conflicts (8.4)'}},
            'claims': [{'id': 't3_fewer_conflicts', 'section': '8.2', 'claim': '"one vs nine"', 'verdict': verdict,
                        'ours': '4 vs 4'}],
            'tests': {'test1': {'seeds': seeds([0, 0]), 'summary': {'mission_time': {'median': 230.1}}},
                      'test2': {'seeds': seeds(conflicts2), 'summary': {'verified': {'mean': 1.0},
                                                                        'pagerank_floor_share': {'median': 0.31}}},
                      'test3': {'seeds': seeds(conflicts3), 'summary': {}}}}


def write(tmp_path, name, doc):
    (tmp_path / name).mkdir()
    (tmp_path / name / 'summary.json').write_text(json.dumps(doc))


def test_one_column_per_discipline_and_dashes_without_a_summary(tmp_path):
    write(tmp_path, 'drop_newest', summary('not reproduced', [4, 5, 3], [4, 4, 5]))
    write(tmp_path, 'unbounded', summary('reproduced', [9, 8, 9], [1, 2, 1]))
    text = fidelity.table(str(tmp_path), ['drop_newest', 'unbounded', 'per_topic'])
    row = [ln for ln in text.splitlines() if ln.startswith('| 1 |')][0]
    assert row.endswith('| not reproduced (4 vs 4) | reproduced (4 vs 4) | — |')
    assert '| drop_newest (default) | 1 not reproduced |' in text
    assert '| Test 2 | drop_newest (default) | 3 | 1 | — | — | — | 0.31 |' in text
    assert 'Seeds per test: drop_newest T1 2, T2 3, T3 3, T4 0' in text


def test_test3_against_test2_gives_medians_and_a_rank_test(tmp_path):
    doc = summary('reproduced', [9, 8, 9, 10, 9], [1, 2, 1, 0, 1])
    rows = fidelity.compare(doc, 'test2', 'test3', ['conflicts'])
    assert rows[0][:3] == ['conflicts (8.4)', '9', '1']
    assert float(rows[0][3]) < 0.05
    assert fidelity.seed_values(doc, 'test4', 'conflicts') == []


def test_live_runs_against_batch_seeds(tmp_path):
    doc = summary('reproduced', [0], [0])
    live = {0: {'conflicts': {'count': 2, 'wrong_winners': 1}}, 1: {'conflicts': {'count': 0, 'wrong_winners': 0}}}
    rows = fidelity.live_vs_batch(live, doc, metrics=('conflicts',))
    assert rows[0][1] == '1 (2, 0)' and rows[0][2] == '0 (0, 0)'
