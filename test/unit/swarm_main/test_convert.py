"""StateRelay and IdStampArray messages <-> core records (swarm_main.convert)."""
from swarm_main import convert
from swarm_main.state_sync import State


def test_states_and_stamps_survive_a_round_trip_through_messages():
    state = State('robot1', 7.5, 90, (1.0, 2.0, -5.0), (0.0, 0.0, 0.0), 4, 'robot2')
    assert convert.state_record(convert.state_msg(state)) == state
    stamps = {'robot2': 2.0, 'BASE': 1.5}
    msg = convert.stamp_array('robot1', 3.0, stamps)
    assert convert.stamp_pairs(msg) == [('BASE', 1.5), ('robot2', 2.0)] and msg.stamp.to_sec() == 3.0
