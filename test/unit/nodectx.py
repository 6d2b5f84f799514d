"""Build a node class on a FakeContext with the parameters the launch would give it."""
import os

from swarm_main.fake_runtime import FakeContext, config
from swarm_main.node_registry import node_class

REPO = os.path.join(os.path.dirname(__file__), '..', '..')
SMALL = os.path.abspath(os.path.join(REPO, 'config', 'missions', 'small.yaml'))

# config files loaded into each node's private namespace (launch/*.launch)
LAUNCH_CONFIG = {
    'globalsync': ['channel.yaml', 'channels/test1.yaml'], 'vehicle_simulator': ['simulator.yaml'],
    'clock': ['clock.yaml'], 'localstatemessage': ['state_sync.yaml'],
    'statemessagemanagement': ['state_sync.yaml'], 'trust': ['trust.yaml'], 'mypagerank': ['trust.yaml'],
    'trusttimespagerank': [], 'movetogoal': [], 'biddingstate': ['mission.yaml'],
    'taskfeed': ['mission.yaml'], 'bidding': ['mission.yaml'], 'auction': ['mission.yaml'],
    'authority': ['mission.yaml'], 'execution': ['mission.yaml'], 'swarmfollow': ['mission.yaml'],
    'monitor': ['mission.yaml'], 'visualizer': ['visualizer.yaml'],
}
GLOBAL_NODES = ('globalsync', 'vehicle_simulator', 'clock', 'biddingstate')


def scenario_params(robots=3):
    params = {'/robot_count': robots, '/scenario/seed': 0, '/scenario/nodes': config('nodes.yaml'),
              '/scenario/mission': SMALL, '/scenario/time_limit': 0.0}
    params.update({'/' + k: v for k, v in config('scenario.yaml').items()})
    return params


def make(node, agent='robot1', private=None, params=None, robots=3, loopback=False, drop=()):
    """(ctx, node instance) for node executable ``node`` of ``agent`` (ignored for global nodes);
    ``drop``: private keys left out."""
    namespace = '' if node in GLOBAL_NODES else agent
    ctx = FakeContext(node, namespace, scenario_params(robots), loopback=loopback)
    if namespace:
        ctx.set_params({'/%s/agent_name' % agent: agent})
    for f in LAUNCH_CONFIG[node]:
        ctx.set_params(config(f))
    ctx.set_params(private or {})
    ctx.set_params(params or {}, private=False)
    for key in drop:
        del ctx.params[ctx.resolve('~' + key)]
    return ctx, node_class(node)(ctx)
