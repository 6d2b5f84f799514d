"""Trust tables (thesis 7.3, 7.3.2, B.3.2)."""
import math

import pytest

from pagerank_trust import validation as v
from pagerank_trust.trust_table import TrustTable
from swarm_runtime.params import ParamError


def robot1(**kw):
    return TrustTable('robot1', **kw)


def test_empty_table_has_only_base():
    assert robot1().table(0.0) == {'BASE': 1.0}


def test_base_itself_gives_no_constant_trust_and_empty_is_empty():
    base = TrustTable('BASE')
    assert base.table(0.0) == {}
    base.contact('robot1', 0.0)
    base.add_reward('robot1', 0.5, 0.0)
    assert base.table(1.0) == {'robot1': 1.0}


def test_hand_computed_normalisation():
    t = robot1()
    for agent in ('robot2', 'robot3'):
        t.contact(agent, 10.0)
    t.add_reward('robot2', 0.5, 9.0)
    t.add_reward('robot2', 1.0, 10.0)
    t.add_reward('robot3', 0.5, 10.0)
    # raw: robot2 1.5, robot3 0.5, BASE 1.0 -> total 3.0
    assert t.raw(11.0) == pytest.approx({'robot2': 1.5, 'robot3': 0.5, 'BASE': 1.0})
    table = t.table(11.0)
    assert table == pytest.approx({'robot2': 0.5, 'robot3': 1 / 6, 'BASE': 1 / 3})
    assert sum(table.values()) == pytest.approx(1.0)


def test_no_self_trust():
    t = robot1()
    t.contact('robot1', 0.0)
    t.add_reward('robot1', 1.0, 0.0)
    assert 'robot1' not in t.table(0.0)


def test_reward_expiry_boundary_inclusive():
    t = robot1(reward_expiration=30.0, contact_timeout=math.inf)
    t.contact('robot2', 0.0)
    t.add_reward('robot2', 1.0, 0.0)
    t.add_reward('robot2', 2.0, 10.0)
    assert t.raw(30.0)['robot2'] == pytest.approx(3.0)   # age exactly 30 s still counts
    assert t.raw(30.001)['robot2'] == pytest.approx(2.0)  # just over: first one expired
    assert t.raw(40.0)['robot2'] == pytest.approx(2.0)
    assert 'robot2' not in t.raw(40.001)
    assert t.table(40.001) == {'BASE': 1.0}


def test_out_of_order_reward_still_expires():
    t = robot1(contact_timeout=math.inf)
    t.contact('robot2', 0.0)
    t.add_reward('robot2', 1.0, 20.0)
    t.add_reward('robot2', 5.0, 0.0)   # older one arrives later
    assert t.raw(40.0)['robot2'] == pytest.approx(1.0)


def test_contact_timeout_boundary_inclusive():
    t = robot1(contact_timeout=5.0)
    t.contact('robot2', 10.0)
    t.add_reward('robot2', 1.0, 10.0)
    assert t.in_contact('robot2', 15.0)
    assert t.table(15.0) == pytest.approx({'robot2': 0.5, 'BASE': 0.5})
    assert not t.in_contact('robot2', 15.001)
    assert t.table(15.001) == {'BASE': 1.0}
    # Contact again: unexpired rewards count again.
    t.contact('robot2', 20.0)
    assert t.table(20.0) == pytest.approx({'robot2': 0.5, 'BASE': 0.5})


def test_rewards_without_contact_give_no_trust():
    t = robot1()
    t.add_reward('robot2', 1.0, 0.0)
    assert t.table(0.0) == {'BASE': 1.0}


def test_contact_older_than_latest_does_not_move_it_back():
    t = robot1()
    t.contact('robot2', 10.0)
    t.contact('robot2', 2.0)
    assert t.in_contact('robot2', 14.0)


def test_base_constant_regardless_of_contact_and_adds_to_rewards():
    t = robot1(base_trust=2.0)
    assert t.raw(100.0) == {'BASE': 2.0}
    t.contact('BASE', 100.0)
    t.add_reward('BASE', 1.0, 100.0)
    t.contact('robot2', 100.0)
    t.add_reward('robot2', 1.0, 100.0)
    assert t.table(100.0) == pytest.approx({'BASE': 0.75, 'robot2': 0.25})


def test_base_trust_zero_gives_empty_table():
    t = robot1(base_trust=0.0)
    assert t.table(0.0) == {}


def test_contacted_agent_without_rewards_is_left_out():
    t = robot1()
    t.contact('robot2', 0.0)
    assert t.table(0.0) == {'BASE': 1.0}


def test_negative_rewards_reduce_and_floor_at_zero():
    t = robot1()
    t.contact('robot2', 0.0)
    t.add_reward('robot2', 1.0, 0.0)
    t.add_reward('robot2', -0.5, 0.0)
    assert t.raw(0.0)['robot2'] == pytest.approx(0.5)
    t.add_reward('robot2', -2.0, 0.0)
    assert 'robot2' not in t.raw(0.0)


def test_non_finite_reward_rejected():
    t = robot1()
    for bad in (math.nan, math.inf):
        with pytest.raises(ValueError, match='add_reward: value must be finite, got %s' % bad):
            t.add_reward('robot2', bad, 0.0)


@pytest.mark.parametrize('kw,name', [({'reward_expiration': -1.0}, 'reward_expiration'),
                                     ({'contact_timeout': math.nan}, 'contact_timeout'),
                                     ({'base_trust': -1.0}, 'base_trust')])
def test_bad_parameters_named(kw, name):
    with pytest.raises(ParamError, match=name):
        robot1(**kw)


# -- validation of received IdValArray / IdStampArray (trust tables, stamp lists) ------------

AGENTS = {'BASE', 'robot1', 'robot2'}


def test_valid_idvals_and_empty_array_accepted():
    assert v.validate_idvals('robot1', [('BASE', 0.5), ('robot2', 0.5)], AGENTS) == (True, '')
    assert v.validate_idvals('robot1', []) == (True, '')
    assert v.validate_idvals('robot9', [('robot8', 0.0)]) == (True, '')  # no roster: any id


@pytest.mark.parametrize('sender,pairs,reason', [
    ('', [('robot2', 0.5)], v.EMPTY_SENDER),
    (None, [('robot2', 0.5)], v.EMPTY_SENDER),
    ('robot9', [('robot2', 0.5)], v.UNKNOWN_SENDER),
    ('robot1', [('robot2', 0.01)] * 65, v.TOO_MANY),
    ('robot1', [('', 0.5)], v.EMPTY_ID),
    ('robot1', [(3, 0.5)], v.EMPTY_ID),
    ('robot1', [('robot9', 0.5)], v.UNKNOWN_ID),
    ('robot1', [('robot2', 0.5), ('robot2', 0.5)], v.DUPLICATE_ID),
    ('robot1', [('robot2', 'x')], v.NOT_A_NUMBER),
    ('robot1', [('robot2', None)], v.NOT_A_NUMBER),
    ('robot1', [('robot2', True)], v.NOT_A_NUMBER),
    ('robot1', [('robot2', math.nan)], v.NON_FINITE),
    ('robot1', [('robot2', math.inf)], v.NON_FINITE),
    ('robot1', [('robot2', -0.1)], v.NEGATIVE),
])
def test_idvals_rejections(sender, pairs, reason):
    assert v.validate_idvals(sender, pairs, AGENTS) == (False, reason)


def test_idvals_max_len_boundary():
    pairs = [('a%d' % i, 0.1) for i in range(3)]
    assert v.validate_idvals('robot1', pairs, max_len=3) == (True, '')
    assert v.validate_idvals('robot1', pairs, max_len=2) == (False, v.TOO_MANY)


def test_valid_stamps_accepted():
    pairs = [('robot1', 99.0), ('robot2', 0.0), ('BASE', 110.0)]
    assert v.validate_stamps('robot1', pairs, AGENTS, now=100.0, max_future=10.0) == (True, '')


@pytest.mark.parametrize('sender,pairs,reason', [
    ('', [('robot2', 1.0)], v.EMPTY_SENDER),
    ('robot9', [('robot2', 1.0)], v.UNKNOWN_SENDER),
    ('robot1', [('robot2', 1.0)] * 65, v.TOO_MANY),
    ('robot1', [('', 1.0)], v.EMPTY_ID),
    ('robot1', [('robot9', 1.0)], v.UNKNOWN_ID),
    ('robot1', [('robot2', 1.0), ('robot2', 2.0)], v.DUPLICATE_ID),
    ('robot1', [('robot2', 'soon')], v.NOT_A_NUMBER),
    ('robot1', [('robot2', math.nan)], v.NON_FINITE),
    ('robot1', [('robot2', math.inf)], v.NON_FINITE),
    ('robot1', [('robot2', -1.0)], v.NEGATIVE),
    ('robot1', [('robot2', 110.001)], v.IN_FUTURE),
])
def test_stamps_rejections(sender, pairs, reason):
    assert v.validate_stamps(sender, pairs, AGENTS, now=100.0, max_future=10.0) == (False, reason)


def test_stamps_future_check_only_with_now():
    assert v.validate_stamps('robot1', [('robot2', 1e9)]) == (True, '')
