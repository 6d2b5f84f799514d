"""Figures' series and tables' numbers from plain data (no ROS, no rosbag, no matplotlib).

Every function takes lists of ``(t, value)`` tuples, dicts and plain records as produced by
``analysis.bagreader`` and returns plain data, so each number in the report can be checked
against hand-computed values. Times are seconds relative to the bag start.

Rules that decide a number (also stated in the report):

* Conflicts (thesis 8.4): one conflict per distinct ``(task, winner_owner, loser_owner)``, however
  many agents logged it and however often. Records whose winner and loser owner are the same
  robot changed no assignment and are not counted (they are reported as ``same_owner_records``).
* Wrong winner: a conflict whose winner's best bid on the task is strictly below the loser's.
  A side's best bid is the highest raw bid (``/<agent>/bid``) its owner placed on that task in the
  whole run; when that owner placed no recorded bid on the task, the highest bid the conflict
  records carry for that side is used instead.
* Packet size per message type (8.5): ``sum(delivered_bytes) / sum(delivered_msgs)`` over all
  links, or the offered counters when nothing of that type was delivered.
* Channel use in bps: ``8 * bytes / duration``. The channel has one FIFO link per directed pair,
  so ``bps_per_link`` (mean over the links that carried the type) is what one agent's stream
  costs one link; this is the number the thesis's "Trust uses 120 bps" compares to.
"""
import bisect
import math
import re

# Relayed topic name (last path component) -> the thesis's message name (8.5).
THESIS_MESSAGE_NAMES = {
    'state': 'State',
    'statestamp': 'Statestamp',
    'TrustTable': 'Trust',
    'bid': 'Bidd',
    'taskstatus': 'Taskstatus',
    'task': 'Task',
}
_NAMES_LOWER = {k.lower(): v for k, v in THESIS_MESSAGE_NAMES.items()}
_NAMES_LOWER.update({'bidd': 'Bidd', 'trusttables': 'Trust'})
MESSAGE_ORDER = ['State', 'Statestamp', 'Trust', 'Bidd', 'Taskstatus', 'Task']

COUNTER_FIELDS = ('offered_msgs', 'offered_bytes', 'delivered_msgs', 'delivered_bytes',
                  'dropped_msgs', 'dropped_bytes')


# ---------------------------------------------------------------------------- names and order

def natural_key(name):
    """Sort key that puts robot2 before robot10."""
    return [int(p) if p.isdigit() else p.lower() for p in re.split(r'(\d+)', str(name))]


def agent_key(name):
    """Sort key: BASE first, then the robots in natural order."""
    return (name != 'BASE', natural_key(name))


def sort_agents(names):
    """BASE first, then the robots in natural order (duplicates removed)."""
    return sorted(set(names), key=agent_key)


def message_type_name(topic):
    """'/robot1/out/TrustTable' or 'TrustTable' -> 'Trust'; unknown topics keep their last part."""
    last = str(topic).strip('/').split('/')[-1]
    return _NAMES_LOWER.get(last.lower(), last)


def _type_order(name):
    return (MESSAGE_ORDER.index(name) if name in MESSAGE_ORDER else len(MESSAGE_ORDER), name)


# ---------------------------------------------------------------------------- odometry

def nearest_neighbour(odom, dt=1.0):
    """Distance from each robot to its nearest other robot on a common time grid.

    ``odom``: {robot: [(t, x, y, z), ...]} sorted by t. The grid is ``k * dt`` for every integer
    k with ``min(first t) <= k*dt <= max(last t)``. At each grid time a robot's position is its
    latest pose at or before that time; a robot with no pose yet, or with no other robot having
    one, gets no point. Returns {robot: [(t, distance), ...]} (3-D Euclidean distance, metres).
    """
    if dt <= 0 or not math.isfinite(dt):
        raise ValueError('dt must be a positive number of seconds, got %r' % (dt,))
    tracks = {r: sorted(p, key=lambda q: q[0]) for r, p in odom.items() if p}
    out = {r: [] for r in odom}
    if len(tracks) < 2:
        return out
    times = {r: [p[0] for p in ps] for r, ps in tracks.items()}
    t_min = min(ts[0] for ts in times.values())
    t_max = max(ts[-1] for ts in times.values())
    k = int(math.ceil(t_min / dt - 1e-9))
    k_end = int(math.floor(t_max / dt + 1e-9))
    while k <= k_end:
        t = k * dt
        pos = {}
        for r, ts in times.items():
            i = bisect.bisect_right(ts, t + 1e-9) - 1
            if i >= 0:
                pos[r] = tracks[r][i][1:4]
        for r, p in pos.items():
            others = [math.dist(p, q) for o, q in pos.items() if o != r]
            if others:
                out[r].append((t, min(others)))
        k += 1
    return out


def distance_travelled(odom):
    """Sum of 3-D distances between consecutive odometry positions: {robot: metres}."""
    out = {}
    for r, poses in odom.items():
        ps = sorted(poses, key=lambda q: q[0])
        out[r] = sum(math.dist(a[1:4], b[1:4]) for a, b in zip(ps, ps[1:]))
    return out


# ---------------------------------------------------------------------------- trust

def trust_series(tables, agent=None):
    """Outgoing trust over time from one agent's TrustTable messages.

    ``tables``: [(t, {other: value}), ...]. Every other agent named in any of the agent's tables
    gets one point per table; a table that does not name it counts as trust 0 (no trust given).
    The agent's own entry, if any, is left out. Returns {other: [(t, value), ...]}.
    """
    others = sort_agents({o for _, tab in tables for o in tab if o != agent})
    out = {o: [] for o in others}
    for t, tab in sorted(tables, key=lambda x: x[0]):
        for o in others:
            out[o].append((t, float(tab.get(o, 0.0))))
    return out


# ---------------------------------------------------------------------------- conflicts (8.4)

def best_bids(bids):
    """{(bidder, task): highest bid} from raw bid records {'sender', 'task', 'bid'}."""
    best = {}
    for b in bids:
        key = (b['sender'], int(b['task']))
        if key not in best or b['bid'] > best[key]:
            best[key] = b['bid']
    return best


def conflict_table(conflicts, bids):
    """Count conflicts and wrong winners (see the module docstring for the rules).

    ``conflicts``: records with keys task, winner_owner, loser_owner, winner_bid, loser_bid,
    agent (where it was logged) and t. ``bids``: raw bid records with sender, task, bid.
    Returns {'count', 'wrong_winners', 'records', 'same_owner_records', 'rows': [...]} where each
    row is one conflict: task, winner, loser, winner_bid, loser_bid, winner_bid_source and
    loser_bid_source ('bid' or 'conflict'), wrong (bool), logged_at (agents), first_time.
    """
    best = best_bids(bids)
    groups = {}
    same_owner = 0
    for c in sorted(conflicts, key=lambda c: c['t']):
        if c['winner_owner'] == c['loser_owner']:
            same_owner += 1
            continue
        key = (int(c['task']), c['winner_owner'], c['loser_owner'])
        g = groups.setdefault(key, {'first_time': c['t'], 'logged_at': set(),
                                    'winner_rec': c['winner_bid'], 'loser_rec': c['loser_bid']})
        g['logged_at'].add(c['agent'])
        g['winner_rec'] = max(g['winner_rec'], c['winner_bid'])
        g['loser_rec'] = max(g['loser_rec'], c['loser_bid'])
    rows = []
    for (task, winner, loser), g in sorted(groups.items(), key=lambda kv: (kv[1]['first_time'], kv[0])):
        row = {'task': task, 'winner': winner, 'loser': loser}
        for side, owner in (('winner', winner), ('loser', loser)):
            if (owner, task) in best:
                row[side + '_bid'], row[side + '_bid_source'] = best[(owner, task)], 'bid'
            else:
                row[side + '_bid'], row[side + '_bid_source'] = g[side + '_rec'], 'conflict'
        row['wrong'] = row['winner_bid'] < row['loser_bid']
        row['logged_at'] = sort_agents(g['logged_at'])
        row['first_time'] = g['first_time']
        rows.append(row)
    return {'count': len(rows), 'wrong_winners': sum(r['wrong'] for r in rows),
            'records': len(conflicts), 'same_owner_records': same_owner, 'rows': rows}


# ---------------------------------------------------------------------------- channel (8.5)

def packet_table(links, duration):
    """Packet size and channel use per message type from the last LinkStats per (src, dst, topic).

    ``links``: [{'src', 'dst', 'topic', offered/delivered/dropped _msgs/_bytes, ...}].
    ``duration``: seconds the cumulative counters cover. Returns {type name: row} with the summed
    counters, ``topic``, ``mean_bytes`` and its ``basis`` ('delivered' or 'offered'),
    ``bps_offered`` and ``bps_delivered`` (all links together), ``links`` (links carrying the
    type), ``senders``, ``bps_per_link`` and ``bps_per_sender`` (offered, mean over links /
    senders). bps values are None when duration is not positive.
    """
    types = {}
    for ln in links:
        name = message_type_name(ln['topic'])
        row = types.setdefault(name, dict({f: 0 for f in COUNTER_FIELDS},
                                          topic=str(ln['topic']).strip('/').split('/')[-1],
                                          _links=set(), _senders=set()))
        for f in COUNTER_FIELDS:
            row[f] += int(ln[f])
        if ln['offered_msgs']:
            row['_links'].add((ln['src'], ln['dst']))
            row['_senders'].add(ln['src'])
    out = {}
    for name in sorted(types, key=_type_order):
        row = types[name]
        n_links, n_senders = len(row.pop('_links')), len(row.pop('_senders'))
        if row['delivered_msgs']:
            row['mean_bytes'] = row['delivered_bytes'] / row['delivered_msgs']
            row['basis'] = 'delivered'
        elif row['offered_msgs']:
            row['mean_bytes'] = row['offered_bytes'] / row['offered_msgs']
            row['basis'] = 'offered'
        else:
            row['mean_bytes'], row['basis'] = None, None
        ok = duration is not None and duration > 0
        row['links'], row['senders'] = n_links, n_senders
        row['bps_offered'] = 8.0 * row['offered_bytes'] / duration if ok else None
        row['bps_delivered'] = 8.0 * row['delivered_bytes'] / duration if ok else None
        row['bps_per_link'] = row['bps_offered'] / n_links if ok and n_links else None
        row['bps_per_sender'] = row['bps_offered'] / n_senders if ok and n_senders else None
        out[name] = row
    return out


def link_table(links):
    """Per directed link (src, dst), all topics together.

    Returns rows sorted by (src, dst) with summed counters, ``drop_rate`` (dropped / offered
    messages, None if nothing offered), ``mean_latency`` (per-topic means weighted by delivered
    messages), ``max_latency`` (s; both None if nothing was delivered) and ``queue_length``
    (messages waiting when the stats were published, summed over topics).
    """
    agg = {}
    for ln in links:
        row = agg.setdefault((ln['src'], ln['dst']), dict({f: 0 for f in COUNTER_FIELDS},
                                                          _lat=0.0, max_latency=0.0,
                                                          queue_length=0))
        for f in COUNTER_FIELDS:
            row[f] += int(ln[f])
        row['_lat'] += float(ln['mean_latency']) * int(ln['delivered_msgs'])
        row['max_latency'] = max(row['max_latency'], float(ln['max_latency']))
        row['queue_length'] += int(ln.get('queue_length', 0))
    rows = []
    for (src, dst) in sorted(agg, key=lambda k: (agent_key(k[0]), agent_key(k[1]))):
        row = agg[(src, dst)]
        lat = row.pop('_lat')
        row['mean_latency'] = lat / row['delivered_msgs'] if row['delivered_msgs'] else None
        if not row['delivered_msgs']:
            row['max_latency'] = None
        row['drop_rate'] = row['dropped_msgs'] / row['offered_msgs'] if row['offered_msgs'] else None
        rows.append(dict(src=src, dst=dst, **row))
    return rows


# ---------------------------------------------------------------------------- mission

def mission_table(statuses, robots, odom):
    """Completions per robot, mission time and distance travelled.

    ``statuses``: TaskStatus records {'t', 'task', 'status', 'owner', 'sender'}. A completion is
    status "completed"; it is credited to ``owner`` (``sender`` when owner is empty), and each
    (robot, task) counts once however many agents reported it. ``mission_time`` is when the last
    task got its first completion report (None without completions).
    """
    first_done = {}
    per_robot = {r: set() for r in robots}
    for s in statuses:
        if s['status'] != 'completed':
            continue
        who = s['owner'] or s['sender']
        per_robot.setdefault(who, set()).add(int(s['task']))
        task = int(s['task'])
        first_done[task] = min(first_done.get(task, math.inf), s['t'])
    travelled = distance_travelled(odom)
    order = sort_agents(per_robot)
    return {
        'mission_time': max(first_done.values()) if first_done else None,
        'tasks_completed': len(first_done),
        'decisions': sum(1 for s in statuses if s['status'] == 'assigned'),
        'tasks_per_robot': {r: len(per_robot[r]) for r in order},
        'task_ids_per_robot': {r: sorted(per_robot[r]) for r in order},
        'distance_travelled': {r: travelled.get(r, 0.0) for r in sort_agents(set(order) | set(travelled))},
    }


def verdict(status_msgs):
    """The monitor's verdict from [(t, text)]: the last message decides.

    Returns {'text', 'verified' (True, False or None when absent/unrecognised), 'time'}.
    """
    if not status_msgs:
        return {'text': None, 'verified': None, 'time': None}
    t, text = sorted(status_msgs, key=lambda x: x[0])[-1]
    s = text.strip()
    if s.startswith('MISSION NOT VERIFIED'):
        verified = False
    elif s.startswith('MISSION VERIFIED'):
        verified = True
    else:
        verified = None
    return {'text': s, 'verified': verified, 'time': t}
