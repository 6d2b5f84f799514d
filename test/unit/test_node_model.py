"""The node model itself: the registry, parameters without code defaults, unread keys."""
import pytest

from nodectx import LAUNCH_CONFIG, make
from swarm_main.fake_runtime import config
from swarm_main.node_registry import NODES, node_class
from swarm_main.params import ParamError
from swarm_main.runtime import resolve, unread_params


def test_every_executable_has_a_class_and_a_shim():
    import os
    here = os.path.join(os.path.dirname(__file__), '..', '..', 'nodes')
    shims = {n for n in os.listdir(here) if n not in ('batch', 'agent')}   # agent: layout:=agent
    assert shims == set(NODES)
    for name in NODES:
        node_class(name)
        text = open(os.path.join(here, name)).read()
        assert "main('%s')" % name in text and len(text.splitlines()) <= 6


def test_names_resolve_as_in_ros():
    assert resolve('~x', 'robot1', 'trust') == '/robot1/trust/x'
    assert resolve('in/state', 'robot1', 'trust') == '/robot1/in/state'
    assert resolve('/clock', 'robot1', 'trust') == '/clock'
    assert resolve('~tick', '', 'globalsync') == '/globalsync/tick'
    assert resolve('x', '', 'globalsync') == '/x'


@pytest.mark.parametrize('node', sorted(NODES))
def test_every_node_builds_from_the_config_files_alone(node):
    agent = 'BASE' if node in ('taskfeed', 'monitor') else 'robot1'
    ctx, _ = make(node, agent)
    assert ctx.exit_code is None


@pytest.mark.parametrize('node', sorted(NODES))
def test_a_missing_parameter_is_one_line_naming_it(node):
    agent = 'BASE' if node in ('taskfeed', 'monitor') else 'robot1'
    keys = sorted(k for f in LAUNCH_CONFIG[node] for k in config(f))
    ctx, _ = make(node, agent)
    empty = {k for f in LAUNCH_CONFIG[node] for k, v in config(f).items() if v == {}}
    for key in sorted(ctx.read_private & set(keys) - empty):   # rosparam cannot store {}: absent
        with pytest.raises(ParamError) as err:
            make(node, agent, drop=[key])
        text = str(err.value)
        assert '~' + key in text and '\n' not in text


def test_every_config_key_is_read_by_some_node():
    read = {}
    for node, files in LAUNCH_CONFIG.items():
        agent = 'BASE' if node in ('taskfeed', 'monitor') else 'robot1'
        ctx, _ = make(node, agent)
        for f in files:
            read.setdefault(f, set()).update(ctx.read_private)
    for f, keys in read.items():
        assert set(config(f)) <= keys, (f, set(config(f)) - keys)


def test_unread_private_keys_are_named():
    ctx, _ = make('auction', private={'relay_rat': 2.0})
    assert unread_params(ctx.private_keys(), ctx.read_private, config('mission.yaml')) == ['relay_rat']
    # a mission.yaml key another task node reads is no warning
    assert 'follow_gain' not in ctx.read_private
    ctx, _ = make('trust')
    assert unread_params(ctx.private_keys(), ctx.read_private, config('trust.yaml')) == []
