"""Figures' series and tables' numbers from plain data (no ROS, no rosbag, no matplotlib).

Every function takes lists of ``(t, value)`` tuples, dicts and plain records as produced by
``analysis.bagreader`` and returns plain data, so each number in the report can be checked
against hand-computed values. Times are sim seconds since the clock started (analysis.bagreader).

Rules that decide a number (also stated in the report):

* Conflicts (thesis 8.4: "conflicting decisions that took place and got overturned due to
  difference in Pagerank"): one conflict per overturn *event*, identified by the task, the
  replaced decision and the replacing decision, each decision by (decider, owner, stamp). Copies
  of one overturn logged at several agents count once; the same pair overturned again in a later
  round (new stamps) counts again. Records whose winner and loser owner are the same robot
  changed no assignment and are not counted (``same_owner_records``).
* Wrong winners ("the number of these tasks that ended with the resulting winner having an
  inferior bid than the loser"): counted per *task*, by how it ended. The final owner is the
  robot whose completion BASE accepted first. A task with at least one conflict is a wrong
  winner when, for some robot the final owner competed with in the task's conflicts (as winner
  or as loser of an overturn: a robot that completes a task it lost has beaten the robot that
  won it), the final owner's bid is below that robot's, comparing the bids the two decisions
  were made on (the Conflict record's ``winner_bid``/``loser_bid``) in the latest event between
  the two. A task that flip-flops r2 -> r1 -> r2 and ends with the better bidder has none. A
  conflicted task BASE never saw completed has no final owner: it is not a wrong winner and is
  counted apart (``unfinished_conflicted_tasks``).
* Wrong winners by the final decision (``wrong_winners_final``, a second count beside 8.4's, issue
  13): the same tasks and the same other robots' bids, but the final owner's bid is the bid of the
  decision its own table held for it when it reported the task completed (its ``taskstatus``),
  i.e. the bid the task "ended with". The two differ when the final owner held two decisions of
  its own: 8.4's pair rule can charge it for a weaker claim of its own that a better decision for
  it (e.g. BASE's seed) replaced later (seen in improved-mode Test 4 runs).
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

# Above this many agents a per-agent figure shows quantiles over the agents, not a line each
# (analysis.figures); the report says so.
MAX_LINES = 6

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

def final_owners(statuses, base='BASE'):
    """{task: robot whose completion BASE accepted first}.

    ``statuses``: TaskStatus records {'t', 'agent', 'task', 'status', 'owner', 'sender'} from the
    agents' own ``taskstatus`` topics (what each authority check accepted). BASE's first
    "completed" record per task (in record time) names the robot; a task BASE never heard
    completed has no final owner.
    """
    out = {}
    for s in sorted(statuses, key=lambda s: s['t']):
        if s['agent'] == base and s['status'] == 'completed':
            out.setdefault(int(s['task']), s['owner'] or s['sender'])
    return out


def _by_agent_and_task(statuses):
    """{(agent, task): that agent's records of the task in time order}."""
    out = {}
    for s in sorted(statuses, key=lambda s: s['t']):
        out.setdefault((s['agent'], int(s['task'])), []).append(s)
    return out


def _ended_bid(own):
    """Bid of the decision for the robot whose own records of a task are `own` (time order) that
    its table held when it reported the task completed (the last accepted 'assigned' record for
    itself before its completion), or None."""
    robot = own[0]['agent'] if own else None
    done = next((s['t'] for s in own if s['status'] == 'completed' and (s['owner'] or s['sender']) == robot), None)
    held = [s for s in own if s['status'] == 'assigned' and s['owner'] == robot
            and (done is None or s['t'] <= done) and s.get('bid') is not None]
    return held[-1]['bid'] if held else None


def _decision_key(c, side):
    return (c[side + '_decider'], c[side + '_owner'], c.get(side + '_stamp'))


def conflict_table(conflicts, statuses, base='BASE'):
    """Conflicts and wrong winners as thesis 8.4 counts them (rules in the module docstring).

    ``conflicts``: records with keys t, agent (where it was logged), task, and for each side
    (winner = the replacing decision, loser = the replaced one) ``_owner``, ``_decider``,
    ``_bid`` and ``_stamp`` (None in bags recorded before stamps existed). ``statuses``: as for
    ``final_owners``. Returns {'count', 'wrong_winners', 'wrong_winners_final', 'records', 'same_owner_records',
    'conflicted_tasks', 'unfinished_conflicted_tasks', 'rows': one per overturn event [task,
    winner, winner_decider, winner_bid, winner_stamp, loser, loser_decider, loser_bid,
    loser_stamp, logged_at, first_time], 'tasks': one per task with a conflict [task,
    final_owner (None if BASE never accepted a completion), events, wrong (None when
    unfinished), beaten: [{robot, final_bid, robot_bid}] the pairs compared, ended_bid (the final
    owner's own decision when it completed, None if unknown), wrong_final]}.
    """
    events = {}
    same_owner = 0
    for c in sorted(conflicts, key=lambda c: c['t']):
        if c['winner_owner'] == c['loser_owner']:
            same_owner += 1
            continue
        key = (int(c['task']), _decision_key(c, 'winner'), _decision_key(c, 'loser'))
        e = events.get(key)
        if e is None:
            e = events[key] = {
                'task': int(c['task']), 'first_time': c['t'], 'logged_at': set(),
                'winner': c['winner_owner'], 'winner_decider': c['winner_decider'],
                'winner_bid': c['winner_bid'], 'winner_stamp': c.get('winner_stamp'),
                'loser': c['loser_owner'], 'loser_decider': c['loser_decider'],
                'loser_bid': c['loser_bid'], 'loser_stamp': c.get('loser_stamp')}
        e['logged_at'].add(c['agent'])
    rows = sorted(events.values(), key=lambda e: (e['first_time'], e['task'], e['winner'], e['loser']))
    for r in rows:
        r['logged_at'] = sort_agents(r['logged_at'])
    finals = final_owners(statuses, base)
    own_records = _by_agent_and_task(statuses) if rows else {}
    tasks = []
    for task in sorted({r['task'] for r in rows}):
        task_rows = [r for r in rows if r['task'] == task]
        final = finals.get(task)
        entry = {'task': task, 'final_owner': final, 'events': len(task_rows), 'wrong': None, 'beaten': []}
        if final is not None:
            # The latest event between the final owner and each robot it competed with decides:
            # the bids the last decisions on that pair were made on.
            latest = {}
            for r in task_rows:
                for me, other in (('winner', 'loser'), ('loser', 'winner')):
                    if r[me] == final:
                        stamp = r[me + '_stamp'] if r[me + '_stamp'] is not None else r['first_time']
                        other_stamp = r[other + '_stamp'] if r[other + '_stamp'] is not None else r['first_time']
                        order = (max(stamp, other_stamp), r['first_time'])
                        if r[other] not in latest or order >= latest[r[other]][0]:
                            latest[r[other]] = (order, r[me + '_bid'], r[other + '_bid'])
            entry['beaten'] = [{'robot': o, 'final_bid': fb, 'robot_bid': ob}
                               for o, (_, fb, ob) in sorted(latest.items(), key=lambda kv: agent_key(kv[0]))]
            entry['wrong'] = any(b['final_bid'] < b['robot_bid'] for b in entry['beaten'])
            entry['ended_bid'] = _ended_bid(own_records.get((final, task), []))
            entry['wrong_final'] = entry['wrong'] if entry['ended_bid'] is None else \
                any(entry['ended_bid'] < b['robot_bid'] for b in entry['beaten'])
        tasks.append(entry)
    return {'count': len(rows), 'wrong_winners': sum(1 for t in tasks if t['wrong']),
            'wrong_winners_final': sum(1 for t in tasks if t.get('wrong_final')),
            'records': len(conflicts), 'same_owner_records': same_owner,
            'conflicted_tasks': len(tasks),
            'unfinished_conflicted_tasks': sum(1 for t in tasks if t['final_owner'] is None),
            'rows': rows, 'tasks': tasks}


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


def _position_before(track, times, t):
    """The latest pose strictly before t: what the channel knew when the state was sent (an
    odometry message stamped t may be handled after a state sent at t)."""
    i = bisect.bisect_left(times, t - 1e-9) - 1
    return track[i][1:4] if i >= 0 else None


def state_delivery_by_band(state_relays, odom, agents, min_dist, max_dist, fixed=None, tail=1.0):
    """Delivery of relayed states by the distance between sender and receiver when sent.

    ``state_relays``: records {'t', 'agent', 'dir' ('out'/'in'), 'sender', 'id', 'stamp'} of
    /<agent>/out/state and /<agent>/in/state. Every state an agent sent is one offer to every
    other agent of ``agents``; it counts as delivered when the receiver's in/state carries the
    same (sender, id, stamp) at or after the send (a relay may send one state twice: a receipt
    counts for the latest earlier offer of that state still open).
    Distances from the latest odometry before the send (``fixed``: {agent: (x, y, z)} for
    agents without odometry, e.g. BASE); offers with a position unknown, and offers in the last
    ``tail`` seconds of the recording (the run ended before they could arrive), are left out. Bands:
    ``inside`` (d < min_dist, unlimited in the thesis's model), ``band`` (min_dist <= d <
    max_dist), ``beyond``. Returns {band: {'offered', 'delivered', 'lost', 'lost_share',
    'latency_median', 'latency_p95', 'latency_max'}} (latency s; None without deliveries).
    """
    fixed = dict(fixed or {})
    tracks = {a: sorted(p, key=lambda q: q[0]) for a, p in odom.items() if p}
    times = {a: [q[0] for q in tr] for a, tr in tracks.items()}

    def where(agent, t):
        if agent in tracks:
            return _position_before(tracks[agent], times[agent], t)
        return fixed.get(agent)

    end = max((r['t'] for r in state_relays), default=0.0)

    # Offers by (receiver, sender, id, stamp); a relay may send one state twice, so a receipt
    # counts for the latest offer of that state sent at or before it that is still open.
    offers = {}
    out = {b: {'offered': 0, 'delivered': 0, '_lat': []} for b in ('inside', 'band', 'beyond')}
    for r in sorted((r for r in state_relays if r['dir'] == 'out'), key=lambda r: r['t']):
        if r['t'] > end - tail:
            continue
        src = r['agent']
        p_src = where(src, r['t'])
        for dst in agents:
            if dst == src:
                continue
            p_dst = where(dst, r['t'])
            if p_src is None or p_dst is None:
                continue
            d = math.dist(p_src, p_dst)
            band = 'inside' if d < min_dist else ('band' if d < max_dist else 'beyond')
            out[band]['offered'] += 1
            offers.setdefault((dst, r['sender'], r['id'], r['stamp']), []).append([r['t'], band, False])
    for r in sorted((r for r in state_relays if r['dir'] == 'in'), key=lambda r: r['t']):
        candidates = offers.get((r['agent'], r['sender'], r['id'], r['stamp']), [])
        open_before = [o for o in candidates if not o[2] and o[0] <= r['t'] + 1e-9]
        if open_before:
            offer = open_before[-1]
            offer[2] = True
            out[offer[1]]['delivered'] += 1
            out[offer[1]]['_lat'].append(r['t'] - offer[0])
    for row in out.values():
        lat = sorted(row.pop('_lat'))
        row['lost'] = row['offered'] - row['delivered']
        row['lost_share'] = row['lost'] / row['offered'] if row['offered'] else None
        row['latency_median'] = lat[len(lat) // 2] if lat else None
        row['latency_p95'] = lat[min(len(lat) - 1, int(math.ceil(0.95 * len(lat))) - 1)] if lat else None
        row['latency_max'] = lat[-1] if lat else None
    return out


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
        # distinct decisions: a decision is (decider, task, stamp), however many agents accepted it
        'decisions': len({(s['sender'], int(s['task']), s.get('stamp')) for s in statuses
                          if s['status'] == 'assigned'}),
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
