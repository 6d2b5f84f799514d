"""swarm_runtime.checks, the one vocabulary of checks for untrusted values, and the modules that use
it: each check's accepted and rejected values, the shared reason strings, and the string '1.5' and
bool rejected as numbers by every entry point (some converted '1.5' with float() before)."""
import math
from dataclasses import replace

import genpy
import numpy as np
import pytest
from geometry_msgs.msg import Point

from adaptive_autonomy.msg import Task as TaskMsg
from pagerank_trust import validation
from pagerank_trust.battery import BatteryRewards
from pagerank_trust.pagerank import DistributedPageRank, normalise
from pagerank_trust.trust_table import TrustTable
from swarm_main.channel import codec
from swarm_main.state_sync import State, validate_state
from swarm_main.world.faults import parse_faults
from swarm_runtime import checks
from swarm_runtime.checks import Rejected
from swarm_runtime.params import ParamError
from task_allocation import auction, authority, mission, status, tasking
from task_allocation.execution import Executor

NUMBERS = [0, -3, 1.5, -2.5e9, 1e300, np.float32(2.5), np.float64(-0.25), np.int64(7)]
NOT_NUMBERS = [True, False, np.bool_(True), '1.5', '', None, [1.0], (1.0,), np.array(1.0), 1j]
NON_FINITE = [math.nan, math.inf, -math.inf, np.float32('nan'), np.float64('inf'), 10 ** 400]


# -- Rejected

def test_rejected_is_a_value_error_whose_str_is_the_reason():
    err = Rejected('stamp not finite')
    assert isinstance(err, ValueError)
    assert err.reason == str(err) == 'stamp not finite'


def test_codec_rejected_is_the_shared_one_with_detail():
    err = codec.Rejected(codec.NOT_ENCODABLE, 'bid nan')
    assert isinstance(err, checks.Rejected)
    assert err.reason == codec.NOT_ENCODABLE
    assert str(err) == 'value not encodable: bid nan'
    assert str(codec.Rejected(codec.SHORT)) == codec.SHORT


# -- finite numbers

@pytest.mark.parametrize('value', NUMBERS)
def test_finite_accepts_real_numbers_unchanged(value):
    assert checks.is_number(value) and checks.is_finite(value)
    assert checks.finite(value) is value


@pytest.mark.parametrize('value', NOT_NUMBERS)
def test_finite_rejects_what_is_not_a_number(value):
    assert not checks.is_number(value) and not checks.is_finite(value)
    with pytest.raises(Rejected, match='^value not a number$'):
        checks.finite(value)


@pytest.mark.parametrize('value', NON_FINITE)
def test_finite_rejects_nan_and_infinities(value):
    assert not checks.is_finite(value)
    with pytest.raises(Rejected, match='^non-finite value$'):
        checks.finite(value)


def test_finite_with_a_reason_uses_it_for_every_failure():
    for value in ('1.5', True, math.nan):
        with pytest.raises(Rejected, match='^bid not finite$'):
            checks.finite(value, checks.BAD_BID)


def test_nonnegative():
    assert checks.nonnegative(0.0) == 0.0 and checks.nonnegative(3) == 3
    with pytest.raises(Rejected, match='^negative value$'):
        checks.nonnegative(-1e-9)
    with pytest.raises(Rejected, match='^value not a number$'):
        checks.nonnegative('1.5')
    with pytest.raises(Rejected, match='^non-finite value$'):
        checks.nonnegative(math.inf)
    with pytest.raises(Rejected, match='^authority not finite and >= 0$'):
        checks.nonnegative(-1.0, checks.BAD_AUTHORITY)


# -- uint32 and ids

@pytest.mark.parametrize('value', [0, 1, 65535, checks.UINT32_MAX])
def test_uint32_accepts(value):
    assert checks.is_uint32(value) and checks.is_task_id(value)
    assert checks.uint32(value) == value and checks.task_id(value) == value


@pytest.mark.parametrize('value', [-1, checks.UINT32_MAX + 1, True, False, 1.0, '1', None, np.int64(1)])
def test_uint32_rejects(value):
    assert not checks.is_uint32(value) and not checks.is_task_id(value)
    with pytest.raises(Rejected, match='^value not a uint32$'):
        checks.uint32(value)
    with pytest.raises(Rejected, match='^task id not a uint32$'):
        checks.task_id(value)


def test_uint32_max_is_defined_once():
    assert checks.UINT32_MAX == 2 ** 32 - 1
    assert mission.UINT32_MAX is checks.UINT32_MAX


def test_agent_id():
    assert checks.is_agent_id('robot1') and checks.agent_id('BASE') == 'BASE'
    for value in ('', None, 3, b'robot1'):
        assert not checks.is_agent_id(value)
        with pytest.raises(Rejected, match='^empty id$'):
            checks.agent_id(value)


# -- stamps

def test_stamp():
    assert checks.is_stamp(-5.0) and checks.stamp(12.5) == 12.5
    assert checks.stamp(0.0, nonnegative=True) == 0.0
    assert not checks.is_stamp(-5.0, nonnegative=True)
    with pytest.raises(Rejected, match='^stamp not finite$'):
        checks.stamp(-0.01, nonnegative=True)
    for value in (math.nan, math.inf, '1.5', True, None):
        assert not checks.is_stamp(value)
        with pytest.raises(Rejected, match='^stamp not finite$'):
            checks.stamp(value)


def test_reason_of():
    assert checks.reason_of(checks.nonnegative, 1.0) == ''
    assert checks.reason_of(checks.nonnegative, -1.0) == checks.NEGATIVE
    assert checks.reason_of(checks.stamp, math.nan, nonnegative=True) == checks.BAD_STAMP


# -- the modules share the reason strings

def test_shared_reasons_are_the_same_strings():
    assert auction.BAD_STAMP is authority.BAD_STAMP is status.BAD_STAMP is tasking.BAD_STAMP is checks.BAD_STAMP
    assert auction.BAD_TASK is status.BAD_TASK is tasking.BAD_ID is checks.BAD_TASK
    assert auction.BAD_VALUE is authority.BAD_BID is status.BAD_BID is checks.BAD_BID
    assert authority.BAD_AUTHORITY is status.BAD_AUTHORITY is checks.BAD_AUTHORITY
    assert (validation.NOT_A_NUMBER, validation.NON_FINITE, validation.NEGATIVE, validation.EMPTY_ID) == (
        checks.NOT_A_NUMBER, checks.NON_FINITE, checks.NEGATIVE, checks.EMPTY_ID)


# -- every entry point rejects the string '1.5' and bool as a number

@pytest.mark.parametrize('value', ['1.5', True])
def test_validation_rejects_strings_and_bool(value):
    # validate_idvals and validate_stamps used to accept '1.5' (float('1.5')).
    assert validation.validate_idvals('robot1', [('robot2', value)]) == (False, validation.NOT_A_NUMBER)
    assert validation.validate_stamps('robot1', [('robot2', value)], now=100.0) == (False, validation.NOT_A_NUMBER)
    assert validation.validate_idvals('robot1', [('robot2', np.float32(0.5))]) == (True, '')


@pytest.mark.parametrize('value', ['1.5', True])
def test_task_allocation_checks_reject_strings_and_bool(value):
    bid = auction.Bid(task=5, bidder='robot1', value=1.0, round=2, stamp=1.0)
    assert auction.check_bid(bid) == (True, '')
    assert auction.check_bid(replace(bid, value=value)) == (False, auction.BAD_VALUE)
    assert auction.check_bid(replace(bid, stamp=value)) == (False, auction.BAD_STAMP)
    assert auction.check_bid(replace(bid, task=value)) == (False, auction.BAD_TASK)

    record = status.StatusRecord(task=5, status=status.ASSIGNED, sender='BASE', owner='robot1',
                                 authority=0.2, bid=1.0, stamp=1.0)
    agents = {'BASE', 'robot1'}
    assert status.check_status(record, agents) == (True, '')
    assert status.check_status(replace(record, authority=value), agents) == (False, status.BAD_AUTHORITY)
    assert status.check_status(replace(record, bid=value), agents) == (False, status.BAD_BID)
    assert status.check_status(replace(record, stamp=value), agents) == (False, status.BAD_STAMP)

    assert authority.check_suggestion('robot1', 'BASE', 0.2, 1.0, 1.0) == (True, '')
    assert authority.check_suggestion('robot1', 'BASE', value, 1.0, 1.0) == (False, authority.BAD_AUTHORITY)
    assert authority.check_suggestion('robot1', 'BASE', 0.2, value, 1.0) == (False, authority.BAD_BID)
    assert authority.check_suggestion('robot1', 'BASE', 0.2, 1.0, value) == (False, authority.BAD_STAMP)

    good = (10, 0, [], 1.0, False, (0.0, 0.0, -1.0), 1.0)
    assert tasking.check_task_message(*good) == (True, '')
    for index, reason in ((0, tasking.BAD_ID), (1, tasking.BAD_PARENT), (3, tasking.BAD_WEIGHT),
                          (6, tasking.BAD_STAMP)):
        fields = list(good)
        fields[index] = value
        assert tasking.check_task_message(*fields) == (False, reason)
    assert tasking.check_task_message(10, 0, [], 1.0, False, (0.0, value, -1.0), 1.0) == (False, tasking.BAD_POSITION)


@pytest.mark.parametrize('value', ['1.5', True])
def test_mission_file_rejects_strings_and_bool(value):
    entries = [{'id': 0, 'weight': 1.0, 'children': [1]}, {'id': 1, 'weight': value, 'position': [0, 0, -1]}]
    with pytest.raises(mission.MissionError, match='task 1: weight must be a finite number > 0'):
        mission.load_mission({'root': 0, 'tasks': entries})
    entries[1].update(weight=1.0, position=[0, value, -1])
    with pytest.raises(mission.MissionError, match=r'task 1: position must be \[x, y, z\] with finite numbers'):
        mission.load_mission({'root': 0, 'tasks': entries})


@pytest.mark.parametrize('value', ['1.5', True])
def test_codec_does_not_encode_strings_or_bool(value):
    # codec's _finite used to take float('1.5').
    c = codec.Codec(['BASE', 'robot1'])
    msg = TaskMsg(sender='BASE', id=3, stamp=genpy.Time(1), parent=0, children=[], metatask=False,
                  weight=1.0, position=Point(0.0, 0.0, -1.0))
    c.encode('task', msg, 'BASE')
    msg.weight = value
    with pytest.raises(codec.Rejected, match='^value not encodable: weight$'):
        c.encode('task', msg, 'BASE')
    msg.weight, msg.position = 1.0, Point(0.0, value, -1.0)
    with pytest.raises(codec.Rejected, match='^value not encodable: coordinate$'):
        c.encode('task', msg, 'BASE')


@pytest.mark.parametrize('value', ['50', True])
def test_state_validation_rejects_a_string_or_bool_battery(value):
    # validate_state used to take float('50').
    state = State('robot1', 1.0, 50, (0.0, 0.0, -1.0), (0.0, 0.0, -1.0), -1, 'robot1')
    assert validate_state(state) == (True, '')
    assert validate_state(replace(state, battery=value)) == (False, 'non-finite battery')


@pytest.mark.parametrize('value', ['1.5', True])
def test_pagerank_trust_rejects_strings_and_bool(value):
    # add_reward, normalise and receive used to take float('1.5').
    with pytest.raises(ValueError, match='add_reward: value must be finite'):
        TrustTable('robot1').add_reward('robot2', value, 0.0)
    with pytest.raises(ValueError, match="trust 'table' -> 'robot2' must be finite and >= 0"):
        normalise({'robot2': value})
    with pytest.raises(ValueError, match="trust 'robot1' -> 'robot2' must be finite and >= 0"):
        DistributedPageRank('robot3').receive('robot1', {'robot2': value}, 0.0)
    with pytest.raises(ValueError, match='weight must be finite and >= 0'):
        BatteryRewards(value)
    battery = BatteryRewards(1.0)
    battery.on_state('robot1', 1.0, value)       # ignored
    battery.on_state('robot2', 1.0, 40)
    assert battery.rewards() == {'robot2': 0.4}


@pytest.mark.parametrize('value', ['1.5', True])
def test_fault_file_and_executor_reject_strings_and_bool(value):
    with pytest.raises(ValueError, match='tolerance must be a finite number > 0'):
        Executor(value)
    with pytest.raises(ParamError, match="'from' must be a number >= 0"):
        parse_faults({'faults': [{'blackout': 'all', 'from': value}]}, ['BASE', 'robot1'])


def test_the_fast_path_for_received_values_gives_the_checks_reasons():
    from pagerank_trust.validation import _number_reason
    for value in [0.0, -0.0, 1.5, 1e308, -1e-300, float('nan'), float('inf'), -float('inf'), 5, -5, True, '1.5', None]:
        assert _number_reason(value) == checks.reason_of(checks.nonnegative, value), value
