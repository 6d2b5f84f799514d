"""The worked examples of docs/extending.md run: the example node and trust source on a
FakeContext, the trust source's rewards through the trust node, the load-aware bid rule against
hand-computed bids, the logistic link model against the linear model's interface and in a Channel
(its loss rate against a binomial test). Whole scenarios with them: test/integration/test_worked_examples.py."""
import math
import os

import genpy
import pytest
from nav_msgs.msg import Odometry
from scipy import stats

from adaptive_autonomy.msg import IdVal, StateRelay
from swarm_main.channel.model import Channel, LinkModel
from swarm_runtime.fake_runtime import FakeContext
from swarm_runtime.params import ParamError
from task_allocation.bidding import Bidder
from task_allocation.mission import load_mission, message_parent
from unit import REPO
from unit.docs.examples import config, load
from unit.nodectx import make, scenario_params

PAGE = os.path.join(REPO, 'docs', 'extending.md')


def example_ctx(node, module, agent='robot1', **private):
    ctx = FakeContext(node, agent, scenario_params())
    ctx.set_params({'/%s/agent_name' % agent: agent})
    ctx.set_params(config(module))
    ctx.set_params(private)
    return ctx


def test_the_page_names_every_example_file():
    text = open(PAGE).read()
    for name in os.listdir(os.path.join(REPO, 'docs', 'examples')):
        assert 'examples/' + name in text, name


# -- a new node: the odometer ---------------------------------------------------------------

def odom(x, y, z=-5.0):
    msg = Odometry()
    msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.position.z = x, y, z
    return msg


def test_odometer_core_sums_the_steps_and_skips_short_ones():
    core = load('example_odometer').Odometer(min_step=0.5)
    for p in [(0, 0, 0), (3, 4, 0), (3.1, 4, 0), (3, 4, 0), (3, 4, 12)]:
        core.add(p)
    assert core.distance == pytest.approx(5.0 + 12.0)
    with pytest.raises(ValueError, match='min_step must be >= 0'):
        load('example_odometer').Odometer(-1)


def test_odometer_node_publishes_the_distance_on_its_timer():
    ctx = example_ctx('odometer', 'example_odometer')
    load('example_odometer').OdometerNode(ctx)
    ctx.deliver('odom', odom(0, 0))
    ctx.deliver('odom', odom(6, 8))
    ctx.advance(1.0)
    ctx.deliver('odom', odom(6, 8, 5.0))
    ctx.advance(1.0)
    assert [m.data for m in ctx.published('odometer')] == pytest.approx([10.0, 20.0])


def test_odometer_node_rejects_a_bad_rate_with_one_line():
    ctx = example_ctx('odometer', 'example_odometer', rate=0.0)
    with pytest.raises(ParamError, match=r'^parameter ~rate: '):
        load('example_odometer').OdometerNode(ctx)


# -- a new trust source: proximity rewards --------------------------------------------------

def state(agent, t, x, y, z=-5.0):
    msg = StateRelay(sender=agent, id=agent, battery=100, task=-1)
    msg.stamp = genpy.Time.from_sec(t)
    msg.pos.x, msg.pos.y, msg.pos.z = x, y, z
    return msg


def test_proximity_core_rewards_near_agents_only():
    core = load('example_proximity_trust').ProximityRewards('robot1', 0.5, 10.0)
    assert core.rewards() == {}                    # own position unknown
    core.on_state('robot1', 1.0, (0, 0, 0))
    core.on_state('robot2', 1.0, (6, 8, 0))       # 10 m: at the radius, nothing
    core.on_state('robot3', 1.0, (3, 4, 0))       # 5 m: half the weight
    core.on_state('robot3', 0.5, (0, 0, 0))       # older: ignored
    core.on_state('BASE', 1.0, (0, 0, 0))         # 0 m: the whole weight
    assert core.rewards() == pytest.approx({'BASE': 0.5, 'robot3': 0.25})


def test_proximity_node_publishes_rewards_and_drops_bad_states():
    ctx = example_ctx('proximitytrust', 'example_proximity_trust', proximity_radius=10.0)
    node = load('example_proximity_trust').ProximityTrust(ctx)
    ctx.deliver('states', state('robot1', 1.0, 0, 0))
    ctx.deliver('states', state('robot2', 1.0, 3, 4))
    ctx.deliver('states', state('intruder', 1.0, 0, 0))
    bad = state('robot3', 1.0, 0, 0)
    bad.pos.x = float('nan')
    ctx.deliver('states', bad)
    ctx.advance(2.0)
    assert [(m.id, round(m.value, 6)) for m in ctx.published('reward')] == [('robot2', 0.25)]
    assert node.drops.counts['bad state'] == 2


def test_proximity_rewards_reach_the_trust_table_through_the_trust_node():
    # the plug: the trust node sums every IdVal on `reward`, whoever publishes it
    ctx, trust = make('trust', 'robot1')
    source = example_ctx('proximitytrust', 'example_proximity_trust', proximity_radius=10.0)
    load('example_proximity_trust').ProximityTrust(source)
    for agent, x in (('robot1', 0.0), ('robot2', 3.0), ('robot3', 8.0)):
        source.deliver('states', state(agent, 1.0, x, 0))
    source.advance(2.0)
    for msg in source.published('reward'):
        ctx.deliver('reward', msg)
    for agent in ('robot2', 'robot3'):
        ctx.deliver('in/TrustTable', trust_packet(agent))
    ctx.advance(2.0)
    table = dict(zip([e.id for e in ctx.published('TrustTable')[-1].data],
                     [e.value for e in ctx.published('TrustTable')[-1].data]))
    # rewards 0.5 * 0.7 and 0.5 * 0.2, BASE's constant base_trust 1.0, normalised
    total = 0.35 + 0.1 + 1.0
    assert table['robot2'] == pytest.approx(0.35 / total, rel=1e-6)
    assert table['robot3'] == pytest.approx(0.1 / total, rel=1e-6)


def trust_packet(agent):
    from adaptive_autonomy.msg import IdValArray
    return IdValArray(id=agent, data=[IdVal(id='BASE', value=1.0)])


# -- a new allocation rule: load-aware bids -------------------------------------------------

def market_tasking(bidder):
    """The example mission, every task on ``bidder``'s market (as Task messages would put it)."""
    tree = load_mission(os.path.join(REPO, 'config', 'missions', 'example.yaml'))
    for t in tree.tasks.values():
        bidder.tasking.on_task(t.id, message_parent(t), list(t.children), t.weight, t.metatask, t.position, 0.0)
    return tree


def test_load_aware_bids_are_value_over_distance_and_load():
    module = load('example_bid_rule')
    bidder = module.LoadAwareBidder('robot1', min_distance=0.1)
    tree = market_tasking(bidder)
    here = (0.0, 0.0, -5.0)
    bids = dict(bidder.bids(0, here))
    assert sorted(bids) == tree.simple_tasks()    # every market task gets a bid
    for task, value in bids.items():
        t = tree.tasks[task]
        assert value == pytest.approx(tree.effective_value(task) / math.dist(here, t.position))
    # holding one task halves every other bid; CostToSell is the bid with one task fewer
    bidder.tasking.mark_assigned(10, 'robot1')
    assert dict(bidder.bids(1, here))[11] == pytest.approx(bids[11] / 2)
    assert bidder.cost_to_sell(10, here) == pytest.approx(bids[10])
    assert bidder.cost_to_sell(11, here) == 0.0
    assert module.load_aware_bid(here, here, 2.0, 0, 0.1) == pytest.approx(20.0)   # distance floor


def test_the_thesis_rule_bids_otherwise_once_a_robot_holds_a_task():
    # with an empty plan both rules bid value / distance; with a task held they differ
    thesis, example = Bidder('robot1'), load('example_bid_rule').LoadAwareBidder('robot1')
    here = (0.0, 0.0, -5.0)
    for bidder in (thesis, example):
        market_tasking(bidder)
    assert dict(thesis.bids(0, here)) == pytest.approx(dict(example.bids(0, here)))
    for bidder in (thesis, example):
        bidder.tasking.mark_assigned(10, 'robot1')
    assert dict(thesis.bids(1, here))[11] != pytest.approx(dict(example.bids(1, here))[11])


def test_load_aware_bidding_node_serves_the_rule():
    module = load('example_bid_rule')
    ctx = FakeContext('bidding', 'robot1', scenario_params())
    ctx.set_params({'/robot1/agent_name': 'robot1'})
    from swarm_runtime.fake_runtime import config as config_file
    ctx.set_params(config_file('mission.yaml'))
    ctx.set_params(config_file('energy.yaml'))
    node = module.LoadAwareBidding(ctx)
    assert isinstance(node.core, module.LoadAwareBidder)
    assert node.core.min_distance == ctx.param('~min_distance') and node.core.tasking.max_tasks == ctx.param(
        '~max_tasks', kind=int)


# -- a new channel model: logistic loss -------------------------------------------------------

def models():
    linear = LinkModel(7.0, 20.0, 1000.0, 0.5)
    return linear, load('example_link_model').LogisticLossLinkModel(7.0, 20.0, 1000.0, 0.5, width=1.5)


def test_logistic_model_keeps_the_linear_models_interface_and_limits():
    linear, logistic = models()
    assert logistic.min_dist == linear.min_dist
    for d in (0.0, 6.99, 7.0, 10.0, 13.5, 19.9, 20.0, 50.0):
        assert logistic.unlimited(d) == linear.unlimited(d)
        assert logistic.in_range(d) == linear.in_range(d)
        assert logistic.bps(d) == linear.bps(d)
        assert 0.0 <= logistic.loss(d) <= 1.0
    assert logistic.loss(7.0) == 0.0 and logistic.loss(20.0) == 1.0
    assert logistic.loss(19.999) == pytest.approx(0.5, abs=1e-3)
    losses = [logistic.loss(7.0 + 0.1 * i) for i in range(130)]
    assert losses == sorted(losses)                       # monotone over the band
    # low over most of the band, then the steep rise: below the linear loss up to 19 m
    assert all(logistic.loss(d) <= linear.loss(d) for d in (7.0 + 0.1 * i for i in range(121)))
    assert logistic.loss(10.0) < linear.loss(10.0) / 10


def test_logistic_model_rejects_bad_parameters():
    cls = load('example_link_model').LogisticLossLinkModel
    with pytest.raises(ParamError, match='^parameter width: '):
        cls(7.0, 20.0, 1000.0, 0.5, width=0.0)
    with pytest.raises(ParamError, match='^parameter mid: '):
        cls(7.0, 20.0, 1000.0, 0.5, mid=30.0)
    with pytest.raises(ValueError, match='needs finite min_dist and max_dist'):
        cls(math.inf, math.inf, math.inf)


def test_a_channel_with_the_logistic_model_loses_what_it_says():
    _, logistic = models()
    d, n = 17.0, 2000
    ch = Channel(['a', 'b'], logistic, lambda a, b: d, seed=3)
    for i in range(n):
        ch.send('a', 'state', i, 10, now=float(i))    # 80 bits, far less than a second of airtime
        ch.advance(float(i) + 0.9)
    delivered = n - ch.stats[('a', 'b', 'state')].dropped_loss
    assert ch.stats[('a', 'b', 'state')].dropped_msgs == n - delivered
    assert stats.binomtest(n - delivered, n, logistic.loss(d)).pvalue > 0.001
