"""StateRelay and IdStampArray messages <-> core records (swarm_main.convert)."""
from swarm_main import convert
from swarm_main.state_sync import State


def test_states_and_stamps_survive_a_round_trip_through_messages():
    state = State('robot1', 7.5, 90, (1.0, 2.0, -5.0), (0.0, 0.0, 0.0), 4, 'robot2')
    assert convert.state_record(convert.state_msg(state)) == state
    stamps = {'robot2': 2.0, 'BASE': 1.5}
    msg = convert.stamp_array('robot1', 3.0, stamps)
    assert convert.stamp_pairs(msg) == [('BASE', 1.5), ('robot2', 2.0)] and msg.stamp.to_sec() == 3.0


def test_state_bytes_are_the_state_message_as_genpy_serialises_it():
    import io
    import random
    rng = random.Random(5)
    for _ in range(500):
        state = State(rng.choice(['robot1', 'BASE', 'rööt', '']), rng.choice([0.0, 12.25, rng.uniform(0, 1e6)]),
                      rng.randint(-128, 127), tuple(rng.uniform(-1e4, 1e4) for _ in range(3)),
                      tuple(rng.uniform(-1e4, 1e4) for _ in range(3)), rng.randint(-1, 2 ** 31 - 1),
                      rng.choice(['robot2', '']))
        out = io.BytesIO()
        convert.state_msg(state).serialize(out)
        assert convert.state_bytes(state) == out.getvalue()


def test_stamp_array_bytes_are_the_stamp_array_as_genpy_serialises_it():
    import io
    import random
    rng = random.Random(6)
    for n in [0, 1, 3, 64]:
        stamps = {rng.choice(['robot', 'BASE', 'rööt']) + str(k): rng.choice([0.0, 3.5, rng.uniform(0, 1e6)])
                  for k in range(n)}
        seconds = rng.uniform(0, 1e6)
        out = io.BytesIO()
        convert.stamp_array('robot1', seconds, stamps).serialize(out)
        assert convert.stamp_array_bytes('robot1', seconds, stamps) == out.getvalue()
