"""analysis.wire_table: the make wire tables from the sweep's runs, and the sweep file they read."""
import os
import types

import yaml

from analysis import wire_table as wt
from swarm_runtime.sweep import spec
from unit import REPO

SWEEP = os.path.join(REPO, 'config', 'sweeps', 'wire.yaml')


def link(src='robot1', dst='robot2', topic='state', delivered=10, size=26, offered=20, latency=2.0):
    return types.SimpleNamespace(src=src, dst=dst, topic=topic, delivered_msgs=delivered,
                                 delivered_bytes=delivered * size, offered_msgs=offered, offered_bytes=offered * size,
                                 dropped_msgs=offered - delivered, mean_latency=latency, dropped_replay=0,
                                 dropped_bad_tag=0, dropped_unknown_sender=0)


def run(time=500.0, tasks=None, bids=(), adversary=None):
    verdict = 'MISSION VERIFIED, mission time %.1f s' % time if time is not None else 'MISSION NOT VERIFIED'
    return {'stats': types.SimpleNamespace(links=[link()]), 'verdict': verdict, 'adversary': adversary,
            'conflicts': [], 'base_completed': {}, 'pagerank': {'robot2': [0.3]}, 'trust': [],
            'true_completed': {'t%d' % i: (10.0 * i, who) for i, who in enumerate(tasks or ['robot1'])},
            'bids': list(bids), 'end': 600.0, 'rewards': {}, 'ages': {}}


class FakeRuns(wt.Runs):
    def __init__(self, root, runs):
        wt.Runs.__init__(self, root)
        self.runs = runs

    def get(self, point, seed):
        return self.runs.get((point, seed))


def test_every_point_the_tables_read_is_in_the_sweep_file_with_its_wire_and_fault(tmp_path):
    s = spec.load(SWEEP, {'out': str(tmp_path)})
    read = set(wt.WIRE_POINTS.values()) | set(wt.INTRUDER_POINTS.values())
    read |= {'base/' + v for _i, _s, _sp, v, _b in wt.ROWS if v != 'faithful'}
    read |= {wt.selfish_point(st, sp, v) for _i, st, sp, v, _b in wt.ROWS}
    assert read == set(s.points)
    args = {p: s.points[p]['args']['test2'] for p in s.points}
    for (codec, auth), p in wt.WIRE_POINTS.items():
        assert (args[p]['codec'], args[p]['auth']) == (codec, auth)
    for _item, strategy, spare, variant, _bound in wt.ROWS:
        a = args[wt.selfish_point(strategy, spare, variant)]
        assert os.path.basename(a['faults']) == 'selfish_%s%s.yaml' % (strategy, '_spare' if spare else '')
        base = args['base/' + variant] if variant != 'faithful' else args[wt.MAIN_POINT]
        assert (a.get('set'), a.get('mode')) == (base.get('set'), base.get('mode'))
        assert float(a['time_limit']) == 600 and (a['codec'], a['auth']) == ('compact', 'true')
    assert args['base/bidcap']['set'] == '/globalsync/bid_cap=true'
    assert args['base/trustcap']['set'] == '/globalsync/trust_cap=0.5'
    assert args['base/recv']['mode'].endswith('receiver_authority.yaml')
    # the packet table's two extra wires run their first seed only, unless seeds:= says otherwise
    assert s.points['wire/ros_auth']['seeds'] == [0] and len(s.points['wire/ros']['seeds']) == 10


def test_the_selfish_fault_files_name_robot2_and_their_strategy():
    from swarm_main.world import adversary
    for _item, strategy, spare, _variant, _bound in wt.ROWS:
        path = os.path.join(REPO, 'config', 'faults', 'selfish_%s%s.yaml' % (strategy, '_spare' if spare else ''))
        with open(path) as f:
            entries = yaml.safe_load(f)['faults']
        parsed = [adversary.parse_selfish(e, ['BASE', 'robot1', 'robot2', 'robot3']) for e in entries]
        assert parsed[0].agent == 'robot2' and all(p.strategy == strategy for p in parsed)
        assert parsed[0].spare == spare
        if strategy == 'reciprocity':
            assert [(p.agent, p.colluder) for p in parsed] == [('robot2', 'robot3'), ('robot3', 'robot2')]


def test_a_selfish_row_compares_the_same_seed_with_and_without_robot2(tmp_path):
    runs = {('wire/compact_auth', 0): run(500.0, ['robot2', 'robot1']),
            ('wire/compact_auth', 1): run(520.0, ['robot2']),
            ('selfish/claim/faithful', 0): run(480.0, ['robot2'] * 4),
            ('selfish/claim/faithful', 1): run(None, ['robot2'] * 2)}
    text = wt.text(FakeRuns(str(tmp_path), runs), [0, 1], parts=('selfish',))
    row = [ln for ln in text.splitlines() if ln.startswith('| (d) | claim | faithful |')][0]
    cells = [c.strip() for c in row.split('|')]
    assert cells[4] == '2'                          # seeds with both runs
    assert cells[11] == '1.0 -> 3.0 (2.0 +- 1.4)'   # tasks by robot2: 4-2 and 2-1
    assert cells[13] == '1/2'                       # verified with robot2
    # a row without runs has no seeds
    assert '| (d) | claim | faithful + receiver authority (authority node) | 0 |' in text


def test_rounding_counts_a_winner_that_float16_turns_into_a_tie(tmp_path):
    bids = [('t1', 0, 'robot1', 1.0001), ('t1', 0, 'robot2', 1.0002), ('t2', 0, 'robot1', 1.0), ('t2', 0, 'robot2', 2.0)]
    text = wt.text(FakeRuns(str(tmp_path), {('wire/ros', 0): run(bids=bids)}), [0], parts=('rounding',))
    assert '| winning bid of a (task, round), float16 | 2 rounds with >= 2 bids | 1 (1 ties) |' in text


def test_packets_writes_the_sizes_for_the_summary_only_with_all_four_wires(tmp_path):
    runs = {(p, 0): run() for p in wt.WIRE_POINTS.values()}
    del runs[('wire/compact', 0)]
    text = wt.text(FakeRuns(str(tmp_path), runs), [0], parts=('packets',))
    assert '| state | 83 | 26.0 | 26.0 | - | 26.0 | <= 40 |' in text
    assert not (tmp_path / 'packets.json').exists()
    runs[('wire/compact', 0)] = run()
    wt.text(FakeRuns(str(tmp_path), runs), [0], parts=('packets',))
    assert (tmp_path / 'packets.json').exists()


def test_a_missing_or_cut_bag_is_no_result(tmp_path):
    folder = tmp_path / 'wire' / 'ros' / 'test2' / 'seed0'
    folder.mkdir(parents=True)
    runs = wt.Runs(str(tmp_path))
    assert runs.get('wire/ros', 0) is None
    (folder / 'run.bag').write_bytes(b'#ROSBAG V2.0\n')
    assert runs.get('wire/ros', 0) is None
