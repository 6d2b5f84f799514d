"""IdValArray messages <-> (id, value) pairs (pagerank_trust.convert)."""
from pagerank_trust import convert


def test_values_survive_a_round_trip_sorted_by_id():
    msg = convert.idval_array('robot1', {'robot2': 0.25, 'BASE': 0.75})
    assert msg.id == 'robot1'
    assert convert.idval_pairs(msg) == [('BASE', 0.75), ('robot2', 0.25)]
