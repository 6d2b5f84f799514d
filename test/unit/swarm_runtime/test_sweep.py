"""swarm_runtime.sweep without running a seed: the sweep file's checks (one line naming the key),
the shipped sweep files, the lock, atomic seed folders and resume, the plain progress line."""
import io
import json
import os

import pytest

from swarm_runtime.sweep import driver, spec, store
from unit import REPO

BASE = """
tests: [test1]
seeds: 0-1
defaults: {mission: config/missions/small.yaml, time_limit: 600}
"""


def load(tmp_path, text, **opts):
    path = tmp_path / 's.yaml'
    path.write_text(text)
    opts.setdefault('out', str(tmp_path / 'out'))
    return spec.load(str(path), opts)


@pytest.mark.parametrize('extra, opts, message', [
    ('colour: red\n', {}, 'colour: unknown key'),
    ('points: {a: {set: {/globalsync/no_such_key: 1}}}\n', {}, 'points.a: set:='),
    ('points: {a: {faults: config/faults/no_such.yaml}}\n', {}, 'points.a: faults:='),
    ('points: {a: {mission: no/such/mission.yaml}}\n', {}, 'points.a: mission:='),
    ('points: {a: {mode: config/options/no_such.yaml}}\n', {}, 'points.a: mode:='),
    ('points: {a: {agnts: 3}}\n', {}, 'points.a.agnts: unknown key'),
    ('', {'seeds': '5-2'}, 'seeds: '),
    ('', {'tests': 'test9'}, 'tests: test9'),
    ('', {'engine': 'spark'}, 'engine:=spark'),
    ('', {'jobs': '0'}, 'jobs:=0'),
    ('', {'points': 'nope'}, 'points:=nope'),
    ('points: {a: {}, b: {}}\nlayout: "{test}/seeds"\n', {}, 'layout: '),
    ('tables: [{kind: pie}]\n', {}, 'tables[0]'),
    ('metrics: [no_such_metric]\n', {}, 'metrics: no_such_metric'),
])
def test_a_bad_sweep_file_or_option_names_its_key(tmp_path, extra, opts, message):
    with pytest.raises(spec.SweepError, match='^' + message.replace('[', r'\[').replace('*', r'\*')):
        load(tmp_path, BASE + extra, **opts)


def test_a_sweep_may_run_any_channel_file_of_the_package(tmp_path):
    s = load(tmp_path, BASE, tests='micromodem', seeds='0')
    assert [t['test'] for t in s.tasks] == ['micromodem']
    with pytest.raises(spec.SweepError, match=r'^tests: test9: valid: test1, test2, test3, test4, .*micromodem'):
        load(tmp_path, BASE, tests='test9')


def test_the_command_line_refuses_an_unknown_option():
    with pytest.raises(spec.SweepError, match='^colour:=red: unknown option'):
        spec.parse_options(['f.yaml', 'colour:=red'])
    assert spec.parse_options(['f.yaml', 'jobs:=2', 'agents:=4'])[1] == {'jobs': '2', 'args': {'agents': '4'}}


def test_tasks_carry_their_files_and_overrides(tmp_path):
    s = load(tmp_path, BASE + 'points: {a: {faults: config/faults/small_lose_robot1.yaml, '
                              'set: {/globalsync/max_queue: 5}}, b: {tests: [test1, test2]}}\n', seeds='3')
    assert [(t['point'], t['test'], t['seed'], t['folder']) for t in s.tasks] == [
        ('a', 'test1', 3, 'a/test1/seed3'), ('b', 'test1', 3, 'b/test1/seed3')]
    a = s.tasks[0]
    assert a['args']['set'] == '/globalsync/max_queue=5' and a['args']['seed'] == '3'
    with open(os.path.join(REPO, 'config', 'faults', 'small_lose_robot1.yaml'), 'rb') as f:
        assert a['files']['faults']['content'] == f.read()
    assert set(a['files']) == {'mission', 'faults'}


def test_the_figures_seed_is_the_lowest_of_the_files_range_whatever_seeds_this_run_has(tmp_path):
    text = BASE + 'points: {a: {}, b: {seeds: 4-6}}\n'
    for opts, drawn in (({}, {('a', 0), ('b', 4)}), ({'seeds': '1'}, set()), ({'seeds': '0-5'}, {('a', 0), ('b', 4)}),
                        ({'figures': 'true', 'seeds': '1'}, {('a', 1), ('b', 1)})):
        s = load(tmp_path, text, **opts)
        assert {(t['point'], t['seed']) for t in s.tasks if t['figures']} == drawn, opts


@pytest.mark.parametrize('name, tasks', [('reproduce', 80), ('sensitivity', 130), ('faults', 400), ('improved', 800),
                                         ('fidelity', 260), ('wire', 202)])
def test_the_shipped_sweep_files_load(tmp_path, name, tasks):
    s = spec.load(os.path.join(REPO, 'config', 'sweeps', name + '.yaml'), {'out': str(tmp_path)})
    assert len(s.tasks) == tasks


def test_the_fidelity_sweep_runs_test1_once_and_each_discipline_summarises_it(tmp_path, monkeypatch):
    from analysis import fidelity, multiseed
    from swarm_runtime.sweep import summary
    s = spec.load(os.path.join(REPO, 'config', 'sweeps', 'fidelity.yaml'), {'out': str(tmp_path), 'seeds': '0-1'})
    sets = {p: {t['args']['set'] for t in s.tasks if t['point'] == p} for p in s.points}
    assert sets == {'drop_newest': {'/globalsync/queue_discipline=drop_newest'},
                    'drop_oldest': {'/globalsync/queue_discipline=drop_oldest'},
                    'unbounded': {'/globalsync/max_queue=0'}, 'per_topic': {'/globalsync/queue_discipline=per_topic'}}
    assert [t['point'] for t in s.tasks if t['test'] == 'test1'] == ['drop_newest', 'drop_newest']
    calls = []
    monkeypatch.setattr(multiseed, 'summarise', lambda root, **kw: calls.append((os.path.basename(root), kw)))
    monkeypatch.setattr(fidelity, 'table', lambda out, disciplines: 'table of %s\n' % ','.join(disciplines))
    assert summary.tables(s) == [('fidelity', str(tmp_path / 'table.md'))]
    assert (tmp_path / 'table.md').read_text() == 'table of drop_newest,drop_oldest,unbounded,per_topic\n'
    assert [c[0] for c in calls] == list(s.points)
    kw = dict(calls)['per_topic']
    assert kw['folders']['test1'].endswith(os.path.join('drop_newest', 'test1', 'seeds'))
    assert kw['folders']['test4'].endswith(os.path.join('per_topic', 'test4', 'seeds'))
    assert kw['only']['test1'] == {0, 1} and kw['tests'] == multiseed.TESTS


def test_materialise_writes_a_file_this_host_lacks(tmp_path):
    from swarm_runtime.sweep import seed
    task = {'args': {'mission': '/no/such/host/path/m.yaml'},
            'files': {'mission': {'path': '/no/such/host/path/m.yaml', 'content': b'x: 1\n'}}}
    args = seed.materialise(task, root=str(tmp_path))
    assert args['mission'].startswith(str(tmp_path)) and open(args['mission'], 'rb').read() == b'x: 1\n'
    here = tmp_path / 'here.yaml'
    here.write_bytes(b'y: 2\n')
    task = {'args': {}, 'files': {'mission': {'path': str(here), 'content': b'y: 2\n'}}}
    assert seed.materialise(task, root=str(tmp_path))['mission'] == str(here)


def test_a_second_sweep_on_one_out_is_refused(tmp_path):
    held = store.lock(str(tmp_path))
    try:
        with pytest.raises(store.LockedError, match='is in use by another sweep'):
            store.lock(str(tmp_path))
    finally:
        held.close()
    store.lock(str(tmp_path)).close()


def test_seed_folders_are_written_aside_and_resume_by_hash(tmp_path):
    task = {'point': 'p', 'test': 'test1', 'seed': 0, 'folder': 'p/test1/seed0', 'args': {'seed': '0'}, 'files': {},
            'keep_bags': False, 'figures': False}
    h = spec.config_hash(task, 'abc')
    assert h != spec.config_hash(task, 'abd') and h != spec.config_hash(dict(task, keep_bags=True), 'abc')
    result = {'seed': 0, 'status': 0, 'verdict': 'MISSION VERIFIED', 'mission_time': 1.0, 'wall_s': 1.0,
              'analysis_error': None, 'workdir': '/scratch/seed0',
              'files': {'metrics.json': b'{"source": "/scratch/seed0/run.bag"}', 'run.log': b'ok\n'}}
    store.write_seed(str(tmp_path), task, result, h)
    folder = tmp_path / 'p' / 'test1' / 'seed0'
    assert json.loads((folder / 'metrics.json').read_text())['source'] == str(folder / 'run.bag')
    assert store.is_done(str(folder), h) and not store.is_done(str(folder), 'other')
    store.write_seed(str(tmp_path), task, dict(result, status=3), h)      # replaced as a whole
    assert not store.is_done(str(folder), h)
    assert sorted(os.listdir(tmp_path / 'p' / 'test1')) == ['seed0']
    (tmp_path / 'p' / 'test1' / '.seed0.partial-1').mkdir()
    store.clean_partials(str(tmp_path), [task])
    assert sorted(os.listdir(tmp_path / 'p' / 'test1')) == ['seed0']


def test_progress_off_a_terminal_is_a_plain_line():
    out = io.StringIO()
    p = driver.Progress(4, 1, stream=out)
    p.advance(failed=True)
    p.tick(force=True)
    assert out.getvalue().strip() == 'sweep: 2/4 seeds done, 1 failed, 0 s elapsed, ETA 0 s'
