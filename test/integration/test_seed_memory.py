"""A seed analysed from memory (swarm_runtime.batch.seed.run_seed) gives the metrics.json the
bag of the same run gives through analysis.pipeline.analyse_bag, key by key (``source`` aside:
the folder there, the bag here); without keep_bag no bag is written, without figures no PNG."""
import json
import os
import subprocess
import sys

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SMALL = os.path.join(REPO, 'config', 'missions', 'small.yaml')

CHILD = r'''
import json, sys
from swarm_runtime.batch.cli import scenario_values
from swarm_runtime.batch.seed import run_seed
out, keep = sys.argv[1], sys.argv[2] == 'keep'
args = scenario_values(['channel:=test1', 'agents:=3', 'mission:=%s' % sys.argv[3], 'time_limit:=600',
                        'duration:=0'])
r = run_seed(args, out, keep_bag=keep, figures=keep)
print(json.dumps({k: r[k] for k in ('status', 'verdict', 'analysis_error')}))
'''


def run_seed(out, keep):
    # a process of its own with the batch runner's pinned hash seed, as `batch seeds:=` runs a seed
    env = dict(os.environ, PYTHONHASHSEED='0')
    proc = subprocess.run([sys.executable, '-c', CHILD, out, 'keep' if keep else 'memory', SMALL],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                          env=env, timeout=300, cwd=REPO)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def load(folder):
    with open(os.path.join(folder, 'metrics.json')) as f:
        return json.load(f)


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_metrics_from_memory_equal_metrics_from_the_bag(tmp_path):
    memory, kept, from_bag = (str(tmp_path / n) for n in ('memory', 'kept', 'from_bag'))
    r = run_seed(memory, keep=False)
    assert r['status'] == 0 and r['analysis_error'] is None
    assert r['verdict'].startswith('MISSION VERIFIED: 4 tasks')
    assert sorted(os.listdir(memory)) == ['metrics.json', 'report.md', 'run.log']
    assert run_seed(kept, keep=True)['status'] == 0
    assert os.path.isfile(os.path.join(kept, 'run.bag'))
    assert any(n.endswith('.png') for n in os.listdir(kept))
    from analysis.pipeline import analyse_bag
    analyse_bag(os.path.join(kept, 'run.bag'), from_bag)
    a, b, k = load(memory), load(from_bag), load(kept)
    assert a['source'] == memory and b['source'] == os.path.join(kept, 'run.bag')
    assert a['figures'] is None and b['figures'] == k['figures'] and b['figures']['pagerank']
    for m in (a, b, k):
        m.pop('source')
    a.pop('figures'), k.pop('figures'), b.pop('figures')
    assert sorted(a) == sorted(b)
    for key in b:
        assert a[key] == b[key], key
    assert k == b
