"""proximitytrust (an example trust source for docs/extending.md, not part of the thesis), every
agent: rewards the agents that are near.

The trust node sums every IdVal reward published on this agent's ``reward`` topic (state rewards
from statemessagemanagement, battery rewards of the trust node itself), so a new trust source is
a node that publishes there. This one gives, once a period, every other agent whose newest known
position lies within ``radius`` of this agent's a reward of ``weight * (1 - d / radius)``: near
neighbours, whose links are fast and reliable on an acoustic channel, earn more trust. Rewards then
expire and count only while in contact, like every other reward (pagerank_trust.trust_table).

Subscribes: states (StateRelay: every known state, this agent's own included; bad ones dropped and
  counted)
Publishes:  reward (IdVal: id = the agent rewarded) every ~period
Parameters (example_proximity_trust.yaml; a real node's file would be config/trust.yaml or its
  own): ~proximity_weight (>= 0, 0 = no rewards), ~proximity_radius (m, > 0), ~proximity_period
  (s sim, > 0); agent_name
"""
import math

from adaptive_autonomy.msg import IdVal, StateRelay

from swarm_runtime import checks
from swarm_runtime.convert import point
from swarm_runtime.nodeutil import DropCounter, agent_set


class ProximityRewards(object):
    """The core, no ROS: newest position per agent -> {agent: reward} for one period."""

    def __init__(self, self_id, weight, radius):
        if not checks.is_finite(weight) or weight < 0:
            raise ValueError('weight must be finite and >= 0, got %r' % (weight,))
        if not checks.is_finite(radius) or radius <= 0:
            raise ValueError('radius must be finite and > 0, got %r' % (radius,))
        self.self_id, self.weight, self.radius = self_id, float(weight), float(radius)
        self._positions = {}        # agent -> (stamp, (x, y, z))

    def on_state(self, agent, stamp, position):
        """A state of ``agent`` stamped ``stamp``; older ones than the newest known are ignored."""
        old = self._positions.get(agent)
        if old is None or stamp > old[0]:
            self._positions[agent] = (float(stamp), tuple(float(v) for v in position))

    def rewards(self):
        """{agent: reward} for this period, ascending names; {} while this agent's own position is unknown."""
        own = self._positions.get(self.self_id)
        if own is None or self.weight <= 0.0:
            return {}
        out = {}
        for agent, (_, position) in sorted(self._positions.items()):
            d = math.dist(own[1], position)
            if agent != self.self_id and d < self.radius:
                out[agent] = self.weight * (1.0 - d / self.radius)
        return out


class ProximityTrust(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        _, _, self.known = agent_set(ctx)
        self.core = ProximityRewards(self.agent, ctx.param('~proximity_weight', low=0.0),
                                     ctx.param('~proximity_radius', low=0.0, low_open=True))
        self.drops = DropCounter(ctx)
        self.pub = ctx.publisher('reward', IdVal, queue_size=50)
        ctx.subscribe('states', StateRelay, self.on_state, queue_size=50)
        ctx.timer(ctx.param('~proximity_period', low=0.0, low_open=True), self.on_timer)

    def on_state(self, msg):
        # states carry other agents' data (relayed over the channel): validate, count, drop
        position = point(msg.pos)
        if (msg.id not in self.known or not checks.is_stamp(msg.stamp.to_sec())
                or not all(checks.is_finite(v) for v in position)):
            return self.drops.drop('bad state')
        self.core.on_state(msg.id, msg.stamp.to_sec(), position)

    def on_timer(self, _now):
        for agent, value in self.core.rewards().items():
            self.pub.publish(IdVal(id=agent, value=value))
