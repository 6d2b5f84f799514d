#!/usr/bin/env python3
"""Issue 14's measurements: wire format, authentication, intruder, selfish agents (no asserts).

    python3 bench/bench_wire.py [--out DIR] [--seeds 0-4] [--only packets,test2,rounding,intruder,selfish]

Runs the batch runner (one process per run, niced, one at a time) on Test 2 and prints markdown
tables:
  packets   mean bytes per frame as delivered (/channel/stats) per topic for codec ros/compact
            x auth false/true (seed 0, default mission), next to the thesis's sizes and the goals
  test2     drop rate, mean latency, mission time over seeds: ros/false vs compact/true
  rounding  from the exact (ros) bags: how often float16 bids change a round's winner, uint16
            authority changes a conflict's outcome, 8-bit trust changes a PageRank order
  intruder  config/faults/intruder.yaml with auth off and on (compact codec, small mission)
  selfish   each strategy of swarm_main.adversary for robot2 against the same seed without it
"""
import argparse
import os
import subprocess
import sys
import tempfile

import rosbag
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(PKG, 'src'))
sys.path.insert(0, PKG)
from swarm_main.codec import AUTH_SCALE, TRUST_SCALE  # noqa: E402

THESIS = {'state': 83, 'statestamp': 88, 'TrustTable': 30, 'bid': 33, 'taskstatus': 41, 'task': None}
GOAL = {'state': 40, 'statestamp': 44, 'TrustTable': 15, 'bid': 16, 'taskstatus': 20, 'task': None}
TOPICS = ('state', 'statestamp', 'TrustTable', 'bid', 'taskstatus', 'task')
SMALL = os.path.join(PKG, 'config', 'missions', 'small.yaml')


def run(out, name, args):
    bag = os.path.join(out, name, 'run.bag')
    os.makedirs(os.path.dirname(bag), exist_ok=True)
    if not os.path.exists(bag):
        cmd = ['nice', '-n', '10', sys.executable, '-m', 'swarm_main.batch', 'bag:=' + bag] + args
        with open(os.path.join(os.path.dirname(bag), 'run.log'), 'w') as log:
            subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=PKG)
    return read(bag)


def read(path):
    r = {'stats': None, 'verdict': None, 'adversary': None, 'conflicts': [], 'base_completed': {},
         'true_completed': {}, 'bids': [], 'trust': [], 'pagerank': {}, 'end': 0.0}
    with rosbag.Bag(path) as bag:
        for topic, msg, t in bag.read_messages():
            now = t.to_sec()
            r['end'] = max(r['end'], now)
            if topic == '/channel/stats':
                r['stats'] = msg
            elif topic == '/channel/adversary':
                r['adversary'] = yaml.safe_load(msg.data)
            elif topic == '/BASE/mission_status':
                r['verdict'] = msg.data
            elif topic.endswith('/conflict'):
                r['conflicts'].append(msg)
            elif topic == '/BASE/in/taskstatus' and msg.status == 'completed':
                r['base_completed'].setdefault(msg.id, now)
            elif topic.startswith('/robot') and topic.endswith('/completed'):
                r['true_completed'].setdefault(msg.id, (now, topic.split('/')[1]))
            elif topic.startswith('/robot') and topic.endswith('/bid') and '/out/' not in topic and '/in/' not in topic:
                r['bids'].append((msg.id, msg.auction, msg.sender, msg.bid))
            elif topic.endswith('/out/TrustTable'):
                r['trust'].append((now, msg.id, {e.id: e.value for e in msg.data}))
            elif topic.endswith('/MyPagerank'):
                r['pagerank'].setdefault(topic.split('/')[1], []).append(msg.data)
    return r


def mission_time(r):
    v = r['verdict'] or ''
    if 'MISSION VERIFIED' in v and 'mission time' in v:
        return float(v.split('mission time')[1].split()[0])
    return None


def per_topic(stats):
    rows = {}
    for ln in stats.links:
        row = rows.setdefault(ln.topic, [0, 0, 0, 0, 0.0])
        row[0] += ln.delivered_msgs
        row[1] += ln.delivered_bytes
        row[2] += ln.offered_msgs
        row[3] += ln.dropped_msgs
        row[4] += ln.mean_latency * ln.delivered_msgs
    return rows


def causes(stats):
    names = [n for n in stats.links[0].__slots__ if n.startswith('dropped_') and n != 'dropped_bytes'] if stats.links else []
    return {n[8:]: sum(getattr(ln, n) for ln in stats.links) for n in names if n != 'dropped_msgs'}


def roster_links(stats):
    return [ln for ln in stats.links if 'intruder' not in (ln.src, ln.dst)]


def summary(r):
    links = roster_links(r['stats'])
    off = sum(ln.offered_msgs for ln in links)
    drop = sum(ln.dropped_msgs for ln in links)
    dl = sum(ln.delivered_msgs for ln in links)
    lat = sum(ln.mean_latency * ln.delivered_msgs for ln in links)
    return {'drop': drop / off if off else None, 'latency': lat / dl if dl else None,
            'time': mission_time(r), 'bytes': sum(ln.offered_bytes for ln in links)}


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def fmt(x, f='%.1f'):
    return '-' if x is None else f % x


# -- tables ----------------------------------------------------------------------------------------

def packets(out, seeds):
    configs = [('ros', 'false'), ('ros', 'true'), ('compact', 'false'), ('compact', 'true')]
    res = {c: run(out, 'packets_%s_%s' % c, ['channel:=test2', 'seed:=%d' % seeds[0], 'codec:=' + c[0],
                                             'auth:=' + c[1], 'time_limit:=3000']) for c in configs}
    print('\n### Packet sizes (B per frame as delivered, Test 2 seed %d, default mission)\n' % seeds[0])
    print('| topic | thesis | ros | ros+auth | compact | compact+auth | goal |')
    print('|---|---|---|---|---|---|---|')
    for t in TOPICS:
        cells = []
        for c in configs:
            row = per_topic(res[c]['stats']).get(t)
            cells.append(fmt(row[1] / row[0] if row and row[0] else None))
        print('| %s | %s | %s | %s |' % (t, THESIS[t] or '-', ' | '.join(cells), ('<= %d' % GOAL[t]) if GOAL[t] else '-'))
    return res


def test2(out, seeds):
    print('\n### Test 2 over seeds %s (default mission, 3 AUVs + BASE)\n' % ','.join(map(str, seeds)))
    print('| wire | seed | drop rate | mean latency (s) | mission time (s) | offered kB |')
    print('|---|---|---|---|---|---|')
    agg = {}
    for codec, auth in (('ros', 'false'), ('compact', 'true')):
        for s in seeds:
            r = run(out, 'test2_%s_%s_%d' % (codec, auth, s), ['channel:=test2', 'seed:=%d' % s, 'codec:=' + codec,
                                                               'auth:=' + auth, 'time_limit:=3000'])
            m = summary(r)
            agg.setdefault((codec, auth), []).append(m)
            print('| %s auth %s | %d | %s | %s | %s | %s |' % (codec, auth, s, fmt(m['drop'], '%.3f'),
                  fmt(m['latency'], '%.2f'), fmt(m['time']), fmt(m['bytes'] / 1000.0)))
    for k, ms in agg.items():
        print('| **%s auth %s mean** | | %s | %s | %s | %s |' % (k[0], k[1], fmt(mean(m['drop'] for m in ms), '%.3f'),
              fmt(mean(m['latency'] for m in ms), '%.2f'), fmt(mean(m['time'] for m in ms)),
              fmt(mean(m['bytes'] for m in ms) / 1000.0)))


def half(x):
    import struct
    return struct.unpack('<e', struct.pack('<e', max(-65504.0, min(65504.0, x))))[0]


def centralised(tables, agents, d=0.85):
    pr = {a: 1.0 / len(agents) for a in agents}
    for _ in range(100):
        new = {a: (1 - d) / len(agents) for a in agents}
        for src, vals in tables.items():
            for dst, v in vals.items():
                if dst in new:
                    new[dst] += d * v
        pr = new
    return pr


def rounding(out, seeds):
    print('\n### How often rounding changes a decision (exact ros bags, Test 2, seeds %s)\n' % ','.join(map(str, seeds)))
    bid_rounds = bid_flips = bid_ties = 0
    conf = conf_flips = 0
    pr_snap = pr_flips = pr_far = sat = nvals = 0
    pr_err = 0.0
    for s in seeds:
        r = run(out, 'test2_ros_false_%d' % s, ['channel:=test2', 'seed:=%d' % s, 'time_limit:=3000'])
        groups = {}
        for task, rnd, sender, value in r['bids']:
            groups.setdefault((task, rnd), {})[sender] = value   # the last bid of a bidder counts
        for bids in groups.values():
            if len(bids) < 2:
                continue
            bid_rounds += 1
            exact = max(sorted(bids), key=lambda b: bids[b])
            q = {b: half(v) for b, v in bids.items()}
            best = max(q.values())
            if sum(1 for v in q.values() if v == best) > 1:
                bid_ties += 1
            if max(sorted(q), key=lambda b: q[b]) != exact:
                bid_flips += 1
        for c in r['conflicts']:
            conf += 1
            qa, qb = round(c.winner_authority * AUTH_SCALE), round(c.loser_authority * AUTH_SCALE)
            if (c.winner_authority > c.loser_authority) != (qa > qb):
                conf_flips += 1
        latest = {}
        for now, owner, vals in r['trust']:
            latest[owner] = vals
            nvals += len(vals)
            sat += sum(1 for v in vals.values() if v > 1.0)
            if len(latest) < 2:
                continue
            agents = sorted(set(latest) | {a for v in latest.values() for a in v})
            exact = centralised(latest, agents)
            quant = centralised({o: {a: min(round(v * TRUST_SCALE), 255) / TRUST_SCALE for a, v in vals.items()}
                                 for o, vals in latest.items()}, agents)
            pr_snap += 1
            pr_err = max(pr_err, max(abs(exact[a] - quant[a]) for a in agents))
            flipped = [(a, b) for a in agents for b in agents
                       if a != b and (exact[a] > exact[b]) != (quant[a] > quant[b])]
            if flipped:
                pr_flips += 1
                # the stated bound: 2 x d x (entries per agent <= 4) x 1/510 = 0.0067
                if any(abs(exact[a] - exact[b]) > 0.0067 for a, b in flipped):
                    pr_far += 1
    print('| decision | compared | changed by rounding | note |')
    print('|---|---|---|---|')
    print('| winning bid of a (task, round), float16 | %d rounds with >= 2 bids | %d (%d ties) | bound: bids closer than 2^-10 relative |'
          % (bid_rounds, bid_flips, bid_ties))
    print('| conflict outcome (authority), uint16 | %d conflicts | %d | bound: authorities closer than 3e-5 |'
          % (conf, conf_flips))
    print('| PageRank order of any pair (centralised PR of the latest tables), 8-bit trust | %d snapshots | %d '
          '(%d with the pair further apart than the bound 0.0067) | max abs PR error %.4f; %d of %d trust values > 1 '
          '(saturated at 1) |' % (pr_snap, pr_flips, pr_far, pr_err, sat, nvals))


def wrong_tasks(r):
    """Tasks BASE heard completed before any robot completed them (or that none did)."""
    wrong = 0
    for task, t_base in r['base_completed'].items():
        truth = r['true_completed'].get(task)
        if truth is None or truth[0] > t_base + 1e-9:
            wrong += 1
    return wrong


def forged_wins(r, authority=1.0):
    return sum(1 for c in r['conflicts'] if c.winner_authority == authority)


def intruder(out, seeds):
    print('\n### Intruder (config/faults/intruder.yaml, Test 2, default mission, compact codec)\n')
    print('Frames counted per reception (a broadcast reaches up to 4 agents).\n')
    print('| auth | seed | forged sent | forged accepted | replays sent | replays accepted | intruder frames dropped '
          'bad_tag / unknown_sender / replay | genuine frames dropped as replay | verdict | mission time (s) | '
          'tasks BASE took as done before any robot | conflicts won with authority 1.0 |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    fault = os.path.join(PKG, 'config', 'faults', 'intruder.yaml')
    for auth in ('false', 'true'):
        for s in seeds[:3]:
            r = run(out, 'intruder_%s_%d' % (auth, s), ['channel:=test2', 'seed:=%d' % s, 'codec:=compact', 'auth:=' + auth,
                                                         'faults:=' + fault, 'time_limit:=3000'])
            a = r['adversary'] or {}
            links = r['stats'].links
            bad = sum(ln.dropped_bad_tag for ln in links if ln.src == 'intruder')
            unk = sum(ln.dropped_unknown_sender for ln in links if ln.src == 'intruder')
            rep = sum(ln.dropped_replay for ln in links if ln.src == 'intruder')
            genuine = sum(ln.dropped_replay for ln in links if ln.src != 'intruder')
            print('| %s | %d | %s | %s | %s | %s | %d / %d / %d | %d | %s | %s | %d | %d |' % (
                auth, s, a.get('intruder_sent', {}).get('forged'), a.get('intruder_accepted', {}).get('forged'),
                a.get('intruder_sent', {}).get('replay'), a.get('intruder_accepted', {}).get('replay'),
                bad, unk, rep, genuine, (r['verdict'] or 'none').split(':')[0], fmt(mission_time(r)),
                wrong_tasks(r), forged_wins(r)))


def selfish(out, seeds):
    print('\n### Selfish robot2 (Test 2, default mission, compact codec, auth on; mean over seeds %s)\n'
          % ','.join(map(str, seeds[:2])))
    print('Conflict records (one per agent whose table changed); "won"/"lost": robot2 was the winning / '
          'overturned decider. Each cell: without -> with the selfish robot2, same seeds.\n')
    print('| strategy | rule | robot2 mean PageRank | conflicts won by robot2 | conflicts lost by robot2 | '
          'tasks completed by robot2 | mission time (s) | frames altered / withheld |')
    print('|---|---|---|---|---|---|---|---|')
    tmp = tempfile.mkdtemp(prefix='bench_wire_')
    receiver = os.path.join(tmp, 'test2_receiver.yaml')
    with open(os.path.join(PKG, 'config', 'channels', 'test2.yaml')) as f:
        chan = yaml.safe_load(f)
    chan['authority'] = 'receiver'
    with open(receiver, 'w') as f:
        yaml.safe_dump(chan, f)
    cases = [('claim', {}, 'faithful', 'test2'), ('claim', {}, 'faithful (receiver authority)', receiver),
             ('inflate', {}, 'faithful', 'test2'), ('inflate', {}, 'improved (bid first)', 'test2'),
             ('reciprocity', {'colluder': 'robot3'}, 'faithful', 'test2'), ('withhold', {}, 'faithful', 'test2')]
    for strategy, extra, rule, channel in cases:
        mode = 'improved' if rule.startswith('improved') else 'faithful'
        entries = [dict({'selfish': 'robot2', 'strategy': strategy, 'from': 0}, **extra)]
        if strategy == 'reciprocity':
            entries.append({'selfish': 'robot3', 'strategy': strategy, 'from': 0, 'colluder': 'robot2'})
        path = os.path.join(tmp, 'selfish_%s.yaml' % strategy)
        with open(path, 'w') as f:
            yaml.safe_dump({'faults': entries}, f)
        acc = {k: [] for k in ('pr0', 'pr1', 'c0', 'c1', 'l0', 'l1', 't0', 't1', 'm0', 'm1', 'alt', 'wh')}
        tag = '%s_%s' % (mode, 'recv' if channel == receiver else 'claim')
        for s in seeds[:2]:
            common = ['channel:=' + channel, 'seed:=%d' % s, 'codec:=compact', 'auth:=true', 'mode:=' + mode,
                      'time_limit:=3000']
            base = run(out, 'selfish_base_%s_%d' % (tag, s), common)
            sel = run(out, 'selfish_%s_%s_%d' % (strategy, tag, s), common + ['faults:=' + path])
            for key, r in (('0', base), ('1', sel)):
                acc['pr' + key].append(mean(r['pagerank'].get('robot2', [])))
                acc['c' + key].append(sum(1 for c in r['conflicts'] if c.winner_decider == 'robot2'))
                acc['l' + key].append(sum(1 for c in r['conflicts'] if c.loser_decider == 'robot2'))
                acc['t' + key].append(sum(1 for _, who in r['true_completed'].values() if who == 'robot2'))
                acc['m' + key].append(mission_time(r))
            a = sel['adversary'] or {}
            acc['alt'].append(a.get('selfish_altered', 0))
            acc['wh'].append(a.get('selfish_withheld', 0))
        print('| %s | %s | %s -> %s | %s -> %s | %s -> %s | %s -> %s | %s -> %s | %s / %s |' % (
            strategy, rule, fmt(mean(acc['pr0']), '%.3f'), fmt(mean(acc['pr1']), '%.3f'),
            fmt(mean(acc['c0'])), fmt(mean(acc['c1'])), fmt(mean(acc['l0'])), fmt(mean(acc['l1'])), fmt(mean(acc['t0'])), fmt(mean(acc['t1'])),
            fmt(mean(acc['m0'])), fmt(mean(acc['m1'])), fmt(mean(acc['alt']), '%.0f'), fmt(mean(acc['wh']), '%.0f')))


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--out', default=os.path.join(tempfile.gettempdir(), 'bench_wire'))
    p.add_argument('--seeds', default='0-4')
    p.add_argument('--only', default='packets,test2,rounding,intruder,selfish')
    a = p.parse_args()
    from swarm_main.batch.cli import parse_seeds
    seeds = parse_seeds(a.seeds)
    os.makedirs(a.out, exist_ok=True)
    print('bench_wire: runs in %s (kept; delete it to re-run)' % a.out)
    for part in a.only.split(','):
        {'packets': packets, 'test2': test2, 'rounding': rounding, 'intruder': intruder, 'selfish': selfish}[part](a.out, seeds)
    sys.stdout.flush()


if __name__ == '__main__':
    main()
