"""IdValArray messages <-> (id, value) pairs (pagerank_trust.convert)."""
from pagerank_trust import convert


def test_values_survive_a_round_trip_sorted_by_id():
    msg = convert.idval_array('robot1', {'robot2': 0.25, 'BASE': 0.75})
    assert msg.id == 'robot1'
    assert convert.idval_pairs(msg) == [('BASE', 0.75), ('robot2', 0.25)]


def test_idval_array_bytes_are_the_array_as_genpy_serialises_it():
    import io
    import random
    rng = random.Random(8)
    for n in [0, 1, 4, 64]:
        values = {rng.choice(['robot', 'BASE', 'rööt']) + str(k): rng.choice([0.0, 0.1, rng.uniform(0, 1), 1e-40])
                  for k in range(n)}
        out = io.BytesIO()
        convert.idval_array('robot1', values).serialize(out)
        assert convert.idval_array_bytes('robot1', values) == out.getvalue()
