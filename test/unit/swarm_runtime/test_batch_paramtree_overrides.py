"""set:= overrides of the batch runner (make sensitivity's sweeps)."""
import pytest

from swarm_runtime.batch.cli import UsageError, parse
from swarm_runtime.batch.paramtree import parse_overrides


def test_an_override_sets_every_matching_parameter_and_is_recorded():
    args, _ = parse(['channel:=test2', 'set:=/globalsync/max_queue=7,/*/statemessagemanagement/relay_threshold=0.5'])
    from swarm_runtime.batch.paramtree import scenario_tree
    tree, _ = scenario_tree(args)
    assert tree.get('/globalsync/max_queue') == 7
    for agent in ('BASE', 'robot1', 'robot2', 'robot3'):
        assert tree.get('/%s/statemessagemanagement/relay_threshold' % agent) == 0.5
    assert tree.get('/robot1/trust/RewardExpiration') != 0.5
    assert '/globalsync/max_queue=7' in tree.get('/scenario/overrides')


@pytest.mark.parametrize('text, message', [
    ('/globalsync/max_qeue=7', '^set:=/globalsync/max_qeue: no such parameter in this scenario$'),
    ('globalsync/max_queue=7', '^set:=globalsync/max_queue=7: not KEY=VALUE with an absolute KEY'),
    ('/globalsync/max_queue', '^set:=/globalsync/max_queue: not KEY=VALUE with an absolute KEY')])
def test_a_key_the_scenario_lacks_or_a_malformed_item_is_one_line(text, message):
    with pytest.raises(UsageError, match=message) as err:
        parse(['set:=' + text])
    assert '\n' not in str(err.value)


def test_parse_overrides_keeps_order():
    assert parse_overrides('/a/b=1, /c=x') == [('/a/b', '1'), ('/c', 'x')]
