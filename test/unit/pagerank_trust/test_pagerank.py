"""PageRank, centralised against networkx and distributed against centralised (5.2, 7.3.2)."""
import math

import networkx as nx
import numpy as np
import pytest

from pagerank_trust.pagerank import DistributedPageRank, normalise, pagerank
from swarm_runtime.params import ParamError

# networkx 2.8's pagerank warns about its own internal call to pagerank_scipy.
pytestmark = pytest.mark.filterwarnings('ignore:networkx.pagerank_scipy is deprecated')


def networkx_pagerank(trust, d=0.85):
    graph = nx.DiGraph()
    graph.add_nodes_from(trust)
    for owner, row in trust.items():
        for other, weight in row.items():
            graph.add_edge(owner, other, weight=weight)
    return nx.pagerank(graph, alpha=d, weight='weight', tol=1e-12)


def random_trust(seed):
    """A swarm's trust graph: robots with random sparse trust, BASE with constant trust from
    every robot, one dangling robot (trusts nobody, not even BASE), one isolated robot (known,
    no edges at all), and sometimes a zero-weight edge."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 9))
    robots = ['robot%d' % i for i in range(n)]
    trust = {'BASE': {}}
    for robot in robots:
        row = {other: float(rng.uniform(0.01, 1.0)) for other in robots
               if other != robot and rng.random() < 0.5}
        row['BASE'] = 1.0
        if rng.random() < 0.3:
            row[robots[0] if robot != robots[0] else robots[1]] = 0.0
        trust[robot] = row
    trust[robots[-1]] = {}                   # dangling
    trust['isolated'] = {}                   # no in or out edges
    for row in trust.values():
        row.pop('isolated', None)
    return trust


# -- centralised ------------------------------------------------------------------------------

def test_hand_computed_symmetric_pair():
    assert pagerank({'a': {'b': 1.0}, 'b': {'a': 1.0}}) == pytest.approx({'a': 0.5, 'b': 0.5})


def test_hand_computed_star():
    # x = 0.05 + 0.425 (1 - 2x)  ->  x = 0.475 / 1.85
    ranks = pagerank({'a': {'c': 1.0}, 'b': {'c': 1.0}, 'c': {'a': 1.0, 'b': 1.0}})
    x = 0.475 / 1.85
    assert ranks == pytest.approx({'a': x, 'b': x, 'c': 1 - 2 * x}, abs=1e-12)


def test_rows_are_normalised():
    scaled = pagerank({'a': {'b': 10.0, 'c': 30.0}, 'b': {'a': 2.0}, 'c': {'a': 1.0}})
    unit = pagerank({'a': {'b': 0.25, 'c': 0.75}, 'b': {'a': 1.0}, 'c': {'a': 1.0}})
    assert scaled == pytest.approx(unit, abs=1e-12)


def test_dangling_spreads_uniformly():
    # b trusts nobody: as if b linked to a and b with 1/2 each.
    ranks = pagerank({'a': {'b': 1.0}, 'b': {}})
    explicit = pagerank({'a': {'b': 1.0}, 'b': {'a': 1.0, 'b': 1.0}})
    assert ranks == pytest.approx(explicit, abs=1e-12)


def test_nodes_only_named_in_rows_are_nodes():
    ranks = pagerank({'a': {'b': 1.0}})
    assert set(ranks) == {'a', 'b'}
    assert sum(ranks.values()) == pytest.approx(1.0)


@pytest.mark.parametrize('seed', range(40))
def test_matches_networkx_on_random_graphs(seed):
    trust = random_trust(seed)
    ours = pagerank(trust)
    reference = networkx_pagerank(trust)
    assert set(ours) == set(reference)
    for agent in reference:
        assert ours[agent] == pytest.approx(reference[agent], abs=1e-8)
    assert sum(ours.values()) == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize('d', [0.0, 0.5, 0.99])
def test_matches_networkx_other_damping(d):
    trust = random_trust(1234)
    ours, reference = pagerank(trust, d=d), networkx_pagerank(trust, d=d)
    for agent in reference:
        assert ours[agent] == pytest.approx(reference[agent], abs=1e-8)


def test_empty_graph():
    assert pagerank({}) == {}


@pytest.mark.parametrize('weight', [-1.0, math.nan, math.inf])
def test_bad_weight_rejected(weight):
    with pytest.raises(ValueError, match="trust 'a' -> 'b' must be finite and >= 0, got %s" % weight):
        pagerank({'a': {'b': weight}})


@pytest.mark.parametrize('d, why', [(1.0, r'1\.0 \(must be < 1\.0\)'), (-0.1, r'-0\.1 \(must be >= 0\.0\)'),
                                    (math.nan, r'nan \(expected float\)')])
def test_bad_damping_rejected(d, why):
    with pytest.raises(ParamError, match='^parameter d: invalid value ' + why):
        pagerank({'a': {'b': 1.0}}, d=d)


def test_non_convergence_raises():
    with pytest.raises(RuntimeError, match='pagerank did not converge in 1 iterations'):
        pagerank({'a': {'b': 1.0}, 'b': {}, 'c': {'a': 1.0}}, max_iter=1)


def test_normalise():
    assert normalise({'a': 1.0, 'b': 3.0, 'c': 0.0}) == {'a': 0.25, 'b': 0.75}
    assert normalise({'a': 0.0}) == {}
    with pytest.raises(ValueError, match="trust 'table' -> 'a' must be finite and >= 0, got -1.0"):
        normalise({'a': -1.0})


# -- distributed ------------------------------------------------------------------------------

def run_distributed(trust, rounds=2000, tol=1e-14):
    """Every agent hears every table every round (full information)."""
    agents = {a: DistributedPageRank(a) for a in trust}
    for step in range(rounds):
        now = float(step)
        tables = {a: agents[a].outgoing(normalise(trust[a])) for a in trust}
        for receiver in agents.values():
            for sender, table in tables.items():
                receiver.receive(sender, table, now)
        before = {a: p.pagerank for a, p in agents.items()}
        for p in agents.values():
            p.update(now)
        if max(abs(agents[a].pagerank - before[a]) for a in agents) < tol:
            break
    return agents


@pytest.mark.parametrize('seed', range(20))
def test_distributed_reaches_centralised(seed):
    trust = random_trust(seed)
    central = pagerank(trust)
    agents = run_distributed(trust)
    for agent, p in agents.items():
        assert p.pagerank == pytest.approx(central[agent], abs=1e-6)
    # A table sums to its sender's PageRank, so every agent can read everyone's authority.
    for p in agents.values():
        known = p.known_pageranks()
        assert set(known) == set(trust)
        for agent in trust:
            assert known[agent] == pytest.approx(central[agent], abs=1e-6)


def test_initial_pagerank_is_one_over_n():
    p = DistributedPageRank('a', agents=['a', 'b', 'c', 'd'])
    assert p.pagerank == 0.25
    assert DistributedPageRank('a').pagerank == 1.0


def test_outgoing_scales_normalised_trust_and_drops_self():
    p = DistributedPageRank('a')
    out = p.outgoing({'b': 1.0, 'c': 3.0, 'a': 5.0}, own_pr=0.4)
    assert out == pytest.approx({'b': 0.1, 'c': 0.3})


def test_dangling_outgoing_covers_every_known_agent_including_self():
    p = DistributedPageRank('a', agents=['a', 'b'])
    p.receive('c', {'b': 0.2}, 0.0)
    out = p.outgoing({}, own_pr=0.3)
    assert out == pytest.approx({'a': 0.1, 'b': 0.1, 'c': 0.1})


def test_update_formula_hand_computed():
    # N = 3 (a, b, c); incoming for a: 0.2 from b, 0.1 from c.
    p = DistributedPageRank('a', d=0.8)
    p.receive('b', {'a': 0.2, 'c': 0.1}, 0.0)
    p.receive('c', {'a': 0.1}, 0.0)
    assert p.update(0.0) == pytest.approx(0.2 / 3 + 0.8 * 0.3)
    assert p.known_pageranks() == pytest.approx({'b': 0.3, 'c': 0.1})


def test_latest_table_replaces_previous():
    p = DistributedPageRank('a')
    p.receive('b', {'a': 0.5}, 0.0)
    p.receive('b', {'a': 0.1}, 1.0)
    assert p.known_pageranks() == {'b': pytest.approx(0.1)}


def test_table_timeout_forgets_silent_senders():
    p = DistributedPageRank('a', table_timeout=10.0)
    p.receive('b', {'a': 0.5}, 0.0)
    p.update(10.0)                      # exactly at the timeout: kept
    assert 'b' in p.known_pageranks()
    p.update(10.5)
    assert p.known_pageranks() == {}
    assert p.known_agents() == {'a'}


def test_tables_kept_forever_by_default():
    p = DistributedPageRank('a')
    p.receive('b', {'a': 0.5}, 0.0)
    p.update(1e9)
    assert 'b' in p.known_pageranks()


@pytest.mark.parametrize('share', [-0.1, math.nan, math.inf])
def test_receive_rejects_bad_share(share):
    with pytest.raises(ValueError, match="trust 'b' -> 'a' must be finite and >= 0, got %s" % share):
        DistributedPageRank('a').receive('b', {'a': share}, 0.0)


def _run_with_silent_agent(table_timeout):
    """robot2 drops out of contact at t=20; its last table (all trust to BASE) stays behind."""
    agents = ['BASE', 'robot1', 'robot2']
    ranks = {a: DistributedPageRank(a, agents=agents, table_timeout=table_timeout) for a in agents}
    trust = {'BASE': {'robot1': 0.5, 'robot2': 0.5}, 'robot1': {'BASE': 0.5, 'robot2': 0.5},
             'robot2': {'BASE': 1.0}}
    for step in range(200):
        now = float(step)
        for sender in agents:
            if sender == 'robot2' and now >= 20:
                continue                      # nobody hears robot2 any more
            # Out of contact, the others' trust tables no longer name robot2 (contact timeout).
            current = trust[sender] if now < 20 else {'BASE': {'robot1': 1.0}, 'robot1': {'BASE': 1.0},
                                                      'robot2': {}}[sender]
            table = ranks[sender].outgoing(current)
            for receiver in agents:
                if receiver == 'robot2' and now >= 20 and sender != 'robot2':
                    continue                  # and robot2 hears nobody
                ranks[receiver].receive(sender, table, now)
        for a in agents:
            ranks[a].update(now)
    return sum(ranks[a].pagerank for a in agents)


def test_stale_table_of_a_silent_agent_inflates_ranks_unless_forgotten():
    # Kept forever, robot2's frozen share keeps feeding BASE while robot2's own rank decays:
    # the ranks no longer sum to 1 (what a Test 2 run showed before table_timeout).
    assert _run_with_silent_agent(None) > 1.05
    assert _run_with_silent_agent(10.0) <= 1.0 + 1e-9


def test_known_agents_and_pageranks_follow_every_receive_and_forget():
    # the counted mentions against a pass over the kept tables, after each step
    import random
    rng = random.Random(11)
    rank = DistributedPageRank('robot1', agents=['BASE'], table_timeout=5.0)
    names = ['BASE', 'robot1', 'robot2', 'robot3', 'robot4', 'robot5']
    now = 0.0
    for _ in range(400):
        now += rng.uniform(0.0, 1.5)
        if rng.random() < 0.7:
            sender = rng.choice(names)
            rank.receive(sender, {a: rng.uniform(0.0, 0.3) for a in rng.sample(names, rng.randint(0, 4))}, now)
        else:
            rank.update(now)
        tables = rank._tables
        expected = {'BASE', 'robot1'} | set(tables)
        for _, table, _ in tables.values():
            expected |= set(table)
        assert rank.known_agents() == expected
        assert rank.known_pageranks() == {s: float(sum(t.values())) for s, (_, t, _) in tables.items()}
