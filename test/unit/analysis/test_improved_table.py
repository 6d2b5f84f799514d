"""analysis.improved_table on hand-made metrics: the numbers of issue 13's table."""
import pytest

from analysis import improved_table


def _m(verified, time, conflicts, wrong, wrong_final, dups, offered, done):
    return {'verdict': {'verified': verified}, 'verdict_mission_time': time,
            'conflicts': {'count': conflicts, 'wrong_winners': wrong, 'wrong_winners_final': wrong_final},
            'completions': {'duplicated_tasks': list(range(dups))},
            'packets': {'types': {'State': {'offered_bytes': offered}}},
            'mission': {'tasks_completed': done}}


def test_row_counts_verified_seeds_sums_wrong_winners_and_takes_medians():
    metrics = [_m(True, 100.0, 2, 1, 0, 0, 2400, 24), _m(True, 300.0, 4, 2, 1, 2, 4800, 24),
               _m(False, None, 6, 0, 0, 1, 1200, 12)]
    r = improved_table.row(metrics)
    assert r['seeds'] == 3 and r['verified'] == pytest.approx(2 / 3.0)
    assert r['time_median'] == pytest.approx(200.0)              # verified seeds only
    assert r['ratio'] == pytest.approx(200.0 / improved_table.REFERENCE)
    assert (r['conflicts_median'], r['wrong_total'], r['wrong_max'], r['wrong_final_total']) == (4, 3, 2, 1)
    assert (r['dup_median'], r['dup_max']) == (1, 2)
    assert r['bytes_per_task'] == pytest.approx(100.0)           # 100, 200, 100 per task


def test_markdown_has_one_line_per_config_and_test(tmp_path):
    import json
    for config, test in (('faithful', 'test1'), ('improved', 'test1'), ('improved', 'test4')):
        folder = tmp_path / config / test / 'seed0'
        folder.mkdir(parents=True)
        (folder / 'metrics.json').write_text(json.dumps(_m(True, 133.4, 0, 0, 0, 0, 2400, 24)))
    text = improved_table.markdown(improved_table.table(str(tmp_path)))
    lines = text.splitlines()
    assert [l.split('|')[1:3] for l in lines[2:]] == [[' faithful ', ' test1 '], [' improved ', ' test1 '],
                                                      [' improved ', ' test4 ']]
    assert '| 1.00 |' in lines[2] and '| 0 / 0 | 0 |' in lines[2]


def test_summary_md_carries_the_table_when_make_improved_ran(tmp_path):
    import json
    from analysis import multiseed
    assert 'make improved' in multiseed.improved_mode_table(str(tmp_path))
    folder = tmp_path / 'improved' / 'improved' / 'test4' / 'seed0'
    folder.mkdir(parents=True)
    (folder / 'metrics.json').write_text(json.dumps(_m(True, 240.8, 0, 0, 0, 0, 2400, 24)))
    md = multiseed.improved_mode_table(str(tmp_path))
    assert '| improved | test4 | 1 | 1.00 | 240.8' in md and 'make improved' not in md
