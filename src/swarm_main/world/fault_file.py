"""A scenario's fault file, read and checked with every fault kind: the world's own (``faults``: lose,
blackout, loss) and the adversaries (``adversary``: intruder, selfish), which register themselves
with ``faults.register`` when their module is imported here. No ROS master."""
import yaml

from swarm_main.world import adversary
from swarm_main.world.faults import KINDS, FaultSchedule, parse_faults
from swarm_runtime.params import ParamError

# Importing adversary registered its kinds; a fault file may name every one of these.
ADVERSARY_KINDS = tuple(k for k in KINDS if KINDS[k].parse.__module__ == adversary.__name__)


def load_faults(path, agents):
    """Read and check a fault file; an empty path = no faults. ParamError on any problem."""
    if not path:
        return FaultSchedule()
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except (IOError, OSError) as err:
        raise ParamError('fault file %s: cannot read (%s)' % (path, err.strerror or err))
    except yaml.YAMLError as err:
        raise ParamError('fault file %s: not YAML (%s)' % (path, ' '.join(str(err).split())))
    return parse_faults(data, agents, 'fault file %s' % path)


def from_params(ctx, agents):
    """The schedule of /scenario/faults (a path; empty or unset = none) for a node context."""
    path = ctx.raw_param('/scenario/faults', '')
    if not isinstance(path, str):
        raise ParamError('parameter /scenario/faults: invalid value %r (expected a path)' % (path,))
    return load_faults(path, agents)
