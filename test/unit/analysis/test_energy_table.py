"""The energy table (analysis.energy_table) from hand-made metrics.json files."""
import json

from analysis.energy_table import table


def write(root, point, seed, verified, time, energy):
    d = root / point / 'test2' / ('seed%d' % seed)
    d.mkdir(parents=True)
    (d / 'metrics.json').write_text(json.dumps({'verdict': {'verified': verified}, 'verdict_mission_time': time,
                                                'energy': energy}))


def test_rows_count_stranded_energy_and_releases(tmp_path):
    write(tmp_path, 'improved', 0, True, 800.0, None)
    write(tmp_path, 'energy_model', 0, False, None, {'stranded': 1, 'per_task_wh': 1.0, 'released': 0})
    write(tmp_path, 'energy_model', 1, True, 700.0, {'stranded': 0, 'per_task_wh': 2.0, 'released': 0})
    lines = table([str(tmp_path)]).splitlines()
    assert lines[2] == '| improved | 1 (0-0) | 1/1 | 800 [800, 800] | none (no model) | - | - |'
    assert lines[3].startswith('| improved + energy model | 2 (0-1) | 1/2 | 700 [700, 700] | 0.5 [')
    assert lines[3].endswith(', 1 of 2 | 1.50 | 0 [0, 0] |')
    assert len(lines) == 4
