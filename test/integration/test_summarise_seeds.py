"""`make reproduce`'s path in small: the batch runner (nodes/batch) runs 2 seeds of Test 1 with
the small mission, then analysis/summarise_seeds summarises them. Needs the built workspace."""
import json
import os
import subprocess

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')


def test_two_seeds_of_test1_summarised(tmp_path):
    seeds = tmp_path / 'test1' / 'seeds'
    proc = subprocess.run(['/usr/bin/python3', os.path.join(REPO, 'nodes', 'batch'), 'channel:=test1', 'agents:=3',
                           'seeds:=0-1', 'out:=%s' % seeds, 'jobs:=2', 'mission:=%s' % SMALL, 'time_limit:=600'],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                          timeout=600, cwd=REPO)
    assert proc.returncode == 0, proc.stdout[-3000:]
    for s in (0, 1):
        assert (seeds / ('seed%d' % s) / 'metrics.json').is_file()
    proc = subprocess.run(['/usr/bin/python3', os.path.join(REPO, 'analysis', 'summarise_seeds'), str(tmp_path)],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                          timeout=300, cwd=REPO)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert 'test1 2 seeds' in proc.stdout
    md = (tmp_path / 'summary.md').read_text()
    doc = json.loads((tmp_path / 'summary.json').read_text())
    assert sorted(doc['tests']['test1']['seeds']) == ['0', '1']
    for s in ('0', '1'):
        entry = doc['tests']['test1']['seeds'][s]
        per_seed = json.loads((seeds / ('seed%s' % s) / 'metrics.json').read_text())
        assert entry['values']['verified'] == 1.0
        assert entry['values']['conflicts'] == per_seed['conflicts']['count']
        assert entry['seed_metrics'] is not None and entry['seed_metrics_source'] in ('metrics.json', 'run.bag')
        assert entry['seed_metrics']['pagerank_convergence']['per_agent']
    assert doc['tests']['test2']['seeds'] == {}
    assert 'Test 1: 2' in md and '_No seeds (results/test2/seeds/seed*/metrics.json)._' in md
    assert len(doc['claims']) == md.count('| **')
    for fname in doc['figures'].values():
        assert (tmp_path / fname).stat().st_size > 1000
