"""CBBA (task_allocation.cbba): one test per receiver action rule of Table 1 (Choi, Brunet & How
2009), bundle construction, and an oracle: on static problems with a perfect channel the converged
CBBA assignment equals a plain sequential greedy auction (SGA) on the same scores, within
tasks x network diameter rounds."""
import math
import random

import pytest

from task_allocation.cbba import (BAD_BID, BAD_DONE, BAD_SENDER, BAD_WINNER, FUTURE_STAMP, LEAVE, RESET,
                                  UPDATE, Cbba, Message, Score, check_message, rule)

# receiver i, sender k, third agents m and n (roster order = tie-break order)
I, K, M, N = 'a', 'b', 'c', 'd'
RANK = {I: 0, K: 1, M: 2, N: 3}


def outbids(y1, z1, y2, z2):
    return y1 > y2 or (y1 == y2 and z1 is not None and (z2 is None or RANK[z1] < RANK[z2]))


def act(zk, yk, zi, yi, sk=None, si=None):
    return rule(I, K, zk, yk, zi, yi, sk or {}, si or {}, outbids)


NEW, OLD = {M: 2.0, N: 2.0}, {M: 1.0, N: 1.0}


# -- sender thinks it wins itself (z_kj = k)
def test_sender_k_receiver_i_update_on_higher_bid_else_leave():
    assert act(K, 5.0, I, 4.0) == UPDATE
    assert act(K, 3.0, I, 4.0) == LEAVE
    assert act(K, 4.0, I, 4.0) == LEAVE          # equal bids: the lower index (i) keeps it


def test_sender_k_receiver_k_update():
    assert act(K, 1.0, K, 4.0) == UPDATE


def test_sender_k_receiver_m_update_if_newer_or_higher():
    assert act(K, 1.0, M, 4.0, sk=NEW, si=OLD) == UPDATE
    assert act(K, 5.0, M, 4.0, sk=OLD, si=NEW) == UPDATE
    assert act(K, 3.0, M, 4.0, sk=OLD, si=NEW) == LEAVE


def test_sender_k_receiver_none_update():
    assert act(K, 1.0, None, 0.0) == UPDATE


# -- sender thinks the receiver wins (z_kj = i)
def test_sender_i_receiver_i_leave():
    assert act(I, 4.0, I, 4.0) == LEAVE


def test_sender_i_receiver_k_reset():
    assert act(I, 4.0, K, 3.0) == RESET


def test_sender_i_receiver_m_reset_if_newer():
    assert act(I, 4.0, M, 3.0, sk=NEW, si=OLD) == RESET
    assert act(I, 4.0, M, 3.0, sk=OLD, si=NEW) == LEAVE


def test_sender_i_receiver_none_leave():
    assert act(I, 4.0, None, 0.0) == LEAVE


# -- sender thinks a third agent m wins (z_kj = m)
def test_sender_m_receiver_i_update_if_newer_and_higher():
    assert act(M, 5.0, I, 4.0, sk=NEW, si=OLD) == UPDATE
    assert act(M, 3.0, I, 4.0, sk=NEW, si=OLD) == LEAVE
    assert act(M, 5.0, I, 4.0, sk=OLD, si=NEW) == LEAVE


def test_sender_m_receiver_k_update_if_newer_else_reset():
    assert act(M, 2.0, K, 4.0, sk=NEW, si=OLD) == UPDATE
    assert act(M, 2.0, K, 4.0, sk=OLD, si=NEW) == RESET


def test_sender_m_receiver_m_update_if_newer():
    assert act(M, 2.0, M, 4.0, sk=NEW, si=OLD) == UPDATE
    assert act(M, 2.0, M, 4.0, sk=OLD, si=NEW) == LEAVE


def test_sender_m_receiver_n_three_cases():
    # s_km > s_im and s_kn > s_in: update
    assert act(M, 1.0, N, 4.0, sk={M: 2.0, N: 2.0}, si={M: 1.0, N: 1.0}) == UPDATE
    # s_km > s_im and y_kj > y_ij: update
    assert act(M, 5.0, N, 4.0, sk={M: 2.0, N: 1.0}, si={M: 1.0, N: 2.0}) == UPDATE
    # s_kn > s_in and s_im > s_km: reset
    assert act(M, 5.0, N, 4.0, sk={M: 1.0, N: 2.0}, si={M: 2.0, N: 1.0}) == RESET
    # none of them: leave
    assert act(M, 3.0, N, 4.0, sk={M: 2.0, N: 1.0}, si={M: 1.0, N: 2.0}) == LEAVE


def test_sender_m_receiver_none_update_if_newer():
    assert act(M, 2.0, None, 0.0, sk=NEW, si=OLD) == UPDATE
    assert act(M, 2.0, None, 0.0, sk=OLD, si=NEW) == LEAVE


# -- sender knows no winner (z_kj = none)
def test_sender_none_receiver_i_leave():
    assert act(None, 0.0, I, 4.0) == LEAVE


def test_sender_none_receiver_k_update():
    assert act(None, 0.0, K, 4.0) == UPDATE


def test_sender_none_receiver_m_update_if_newer():
    assert act(None, 0.0, M, 4.0, sk=NEW, si=OLD) == UPDATE
    assert act(None, 0.0, M, 4.0, sk=OLD, si=NEW) == LEAVE


def test_sender_none_receiver_none_leave():
    assert act(None, 0.0, None, 0.0) == LEAVE


# -- bundle, release, completion, recovery, validation

TASKS = {1: ((10.0, 0.0, 0.0), 1.0), 2: ((20.0, 0.0, 0.0), 1.0), 3: ((-10.0, 0.0, 0.0), 1.0)}
ANCHOR = ((0.0, 0.0, 0.0), 0.0)


def test_bundle_bids_never_increase_and_respect_limit():
    agent = Cbba('r1', ['BASE', 'r1', 'r2'], Score('utility'), limit=2)
    agent.build(ANCHOR, TASKS)
    assert len(agent.bundle) == 2
    bids = [agent.y[t] for t in agent.bundle]
    assert bids == sorted(bids, reverse=True)


def test_outbid_task_cuts_bundle_and_resets_later_tasks():
    agent = Cbba('r1', ['BASE', 'r1', 'r2'])
    agent.build(ANCHOR, TASKS)
    first, rest = agent.bundle[0], agent.bundle[1:]
    msg = Message('r2', 1.0, {first: agent.y[first] + 1.0}, {first: 'r2'}, times={'r2': 1.0})
    agent.receive(msg)
    assert agent.bundle == [] and agent.lost == [first] + rest
    assert agent.z[first] == 'r2' and all(agent.z[t] is None and agent.y[t] == 0.0 for t in rest)


def test_base_bids_for_nothing_but_relays():
    base = Cbba('BASE', ['BASE', 'r1'], bidder=False)
    assert base.build(ANCHOR, TASKS) is False and base.bundle == []
    base.receive(Message('r1', 1.0, {1: 0.5}, {1: 'r1'}, times={'r1': 1.0}))
    assert base.message(2.0).winners == {1: 'r1'}


def test_completion_is_final_and_travels_in_messages():
    a, b = Cbba('r1', ['BASE', 'r1', 'r2']), Cbba('r2', ['BASE', 'r1', 'r2'])
    a.build(ANCHOR, TASKS)
    task = a.bundle[0]
    a.complete(task, 'r1')
    b.receive(a.message(1.0))
    assert b.done == {task: 'r1'}
    b.build(ANCHOR, TASKS)
    assert task not in b.bundle


def test_forget_winner_releases_its_tasks_and_ignores_it():
    a = Cbba('r1', ['BASE', 'r1', 'r2'])
    a.receive(Message('r2', 1.0, {1: 0.9, 2: 0.8}, {1: 'r2', 2: 'r2'}, times={'r2': 1.0}))
    assert a.forget_winner('r2') == [1, 2]
    a.receive(Message('BASE', 2.0, {1: 0.9}, {1: 'r2'}, times={'BASE': 2.0, 'r2': 5.0}))
    assert a.z[1] is None


@pytest.mark.parametrize('msg, reason', [
    (Message('x', 1.0, {1: 1.0}, {1: 'r1'}), BAD_SENDER),
    (Message('r1', 1.0, {1: -1.0}, {1: 'r1'}), BAD_BID),
    (Message('r1', 1.0, {1: math.nan}, {1: 'r1'}), BAD_BID),
    (Message('r1', 1.0, {1: 1.0}, {1: 'zz'}), BAD_WINNER),
    (Message('r1', 1.0, {1: 1.0}, {1: None}, frozenset([1])), BAD_DONE),
    (Message('r1', 99.0, {}, {}), FUTURE_STAMP),
])
def test_malformed_messages_are_named(msg, reason):
    assert check_message(msg, {'BASE', 'r1', 'r2'}, now=10.0) == reason


def test_score_rejects_bad_parameters():
    with pytest.raises(ValueError, match='discount must be in'):
        Score(discount=1.5)
    with pytest.raises(ValueError, match='not one of'):
        Score('makespan')


# -- the oracle: CBBA on a perfect channel = sequential greedy auction on the same scores

def sga(agents, anchors, tasks, score, limit):
    """Centralised SGA: repeatedly give the (agent, task) pair of the highest marginal gain
    (capped at the agent's previous bid, as CBBA bids are; ties: lower agent index, then lower
    task id) until nothing positive is left."""
    paths = {a: [] for a in agents}
    last = {a: math.inf for a in agents}
    count = {a: 0 for a in agents}
    out = {}
    free = set(tasks)
    while free:
        best = None
        for a in agents:
            if limit and count[a] >= limit:
                continue
            for t in sorted(free):
                gain, new = score.marginal(anchors[a], paths[a], t, tasks)
                bid = min(gain, last[a])
                if bid > 0.0 and (best is None or bid > best[0]):
                    best = (bid, a, t, new)
        if best is None:
            break
        bid, a, t, new = best
        out[t], paths[a], last[a] = a, score.order(anchors[a], new, tasks), bid
        count[a] += 1
        free.discard(t)
    return out


def random_graph(rng, n):
    """A connected random graph on range(n) (a random tree plus random extra edges)."""
    edges = set()
    for v in range(1, n):
        u = rng.randrange(v)
        edges.add((u, v))
    for u in range(n):
        for v in range(u + 1, n):
            if rng.random() < 0.3:
                edges.add((u, v))
    return {v: sorted({b for a, b in edges if a == v} | {a for a, b in edges if b == v}) for v in range(n)}


def diameter(graph):
    best = 0
    for src in graph:
        dist, frontier = {src: 0}, [src]
        while frontier:
            nxt = []
            for v in frontier:
                for w in graph[v]:
                    if w not in dist:
                        dist[w] = dist[v] + 1
                        nxt.append(w)
            frontier = nxt
        best = max(best, max(dist.values()))
    return best


def run_cbba(agents, anchors, tasks, score, limit, graph, max_rounds=10000):
    """Synchronous CBBA rounds (build, then every agent hears its neighbours' messages of the
    same round). Returns (assignment, rounds until nothing changed)."""
    nodes = [Cbba(a, agents, score, limit) for a in agents]
    for rnd in range(1, max_rounds):
        before = [(dict(c.y), dict(c.z), list(c.bundle)) for c in nodes]
        for c, a in zip(nodes, agents):
            c.build(anchors[a], tasks)
        msgs = [c.message(float(rnd)) for c in nodes]
        for v, c in enumerate(nodes):
            for w in graph[v]:
                c.receive(msgs[w])
        after = [(dict(c.y), dict(c.z), list(c.bundle)) for c in nodes]
        if after == before:
            views = [c.assignment() for c in nodes]
            assert all(v == views[0] for v in views), 'converged without agreement'
            return views[0], rnd - 1
    raise AssertionError('no convergence in %d rounds' % max_rounds)


@pytest.mark.parametrize('kind, instances', [('discounted', 50), ('utility', 12)])
def test_converged_cbba_equals_sga_on_static_instances(kind, instances):
    # 50 instances of the default score; 12 of the thesis's (slower: a greedy plan per insertion)
    rng = random.Random(2009)
    score = Score(kind, discount=0.99, speed=0.5)
    for instance in range(instances):
        n_agents, n_tasks = rng.randint(2, 6), rng.randint(5, 30)
        agents = ['r%d' % n for n in range(n_agents)]
        anchors = {a: ((rng.uniform(-50, 50), rng.uniform(-50, 50), -10.0), 0.0) for a in agents}
        tasks = {100 + t: ((rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-50, 0)),
                           rng.choice([0.25, 0.5, 1.0])) for t in range(n_tasks)}
        limit = rng.choice([0, 0, 3, 5])
        graph = random_graph(rng, n_agents)
        got, rounds = run_cbba(agents, anchors, tasks, score, limit, graph)
        assert got == sga(agents, anchors, tasks, score, limit), 'instance %d' % instance
        assert rounds <= n_tasks * diameter(graph), 'instance %d: %d rounds' % (instance, rounds)
