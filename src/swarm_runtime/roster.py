"""Agent names of a scenario, from parameters.

``/agents`` (a list) names every agent explicitly. Without it the names are built from
``/robot_count``, ``/robot_prefix`` (default "robot") and ``/base_name`` (default "BASE"):
BASE, robot1 .. robotN. roslaunch cannot loop, so the launch sets the count.
"""
import re

from swarm_runtime.params import ParamError, check

_NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]*$')


def agent_names(get_param):
    """Return (base_name, [robot names]) using `get_param(name, default)`."""
    base = get_param('/base_name', 'BASE')
    names = get_param('/agents', None)
    if names is None:
        count = check('/robot_count', get_param('/robot_count', None), int, low=1)
        prefix = get_param('/robot_prefix', 'robot')
        names = [base] + ['%s%d' % (prefix, i) for i in range(1, count + 1)]
    if not isinstance(names, list) or len(set(names)) != len(names):
        raise ParamError("parameter /agents: invalid value %r (expected a list of distinct names)" % (names,))
    for n in names:
        if not isinstance(n, str) or not _NAME.match(n):
            raise ParamError("parameter /agents: invalid agent name %r" % (n,))
    return base, [n for n in names if n != base]


def check_known(param_name, mapping, known):
    """Every key of a per-agent mapping parameter must be a known agent."""
    for name in mapping:
        if name not in known:
            raise ParamError("parameter %s: unknown agent name %r (agents: %s)"
                             % (param_name, name, ', '.join(known)))
