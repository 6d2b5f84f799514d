"""trust (thesis 7.3, B.3.2): this agent's normalised trust in every other agent.

Sums the unexpired trust rewards per agent, counts only agents it exchanged trust packets with
within the contact timeout, adds the constant trust every agent gives BASE, and normalises.
Another trust source is another node publishing IdVal rewards on `reward`.

Subscribes: reward (IdVal: id = agent rewarded), in/TrustTable (IdValArray: the sender is in
  contact; bad arrays are dropped and counted); with ~battery_reward > 0 also states
  (StateRelay: every agent's battery level, pagerank_trust.battery)
Publishes:  TrustTable (IdValArray, id = this agent, data = normalised trust) at ~trust_rate;
  with ~battery_reward > 0 also reward (IdVal: each robot's battery reward, once a trust period)
Parameters (config/trust.yaml): ~RewardExpiration (s), ~external_contact_timeout (s) (a mode file
  may override both: config/options/field_timing.yaml),
  ~base_trust, ~trust_rate (Hz sim), ~max_entries, ~battery_reward (0 = off), ~contact_fade (s, 0 = thesis; mode:=improved
  may override it, swarm_runtime.options); agent_name
"""
from adaptive_autonomy.msg import IdVal, IdValArray, StateRelay
from pagerank_trust.battery import BatteryRewards
from pagerank_trust.trust_table import TrustTable
from pagerank_trust.validation import validate_idvals
from pagerank_trust.convert import idval_array_bytes, idval_pairs
from swarm_runtime import checks
from swarm_runtime.options import option
from swarm_runtime.nodeutil import DropCounter, agent_set


class Trust(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        base, _, self.known = agent_set(ctx)
        self.max_entries = ctx.param('~max_entries', kind=int, low=1)
        self.table = TrustTable(self.agent, option(ctx, 'RewardExpiration', low=0.0, allow_inf=True),
                                option(ctx, 'external_contact_timeout', low=0.0, allow_inf=True),
                                base_id=base, base_trust=ctx.param('~base_trust', low=0.0),
                                contact_fade=option(ctx, 'contact_fade', low=0.0))
        self.drops = DropCounter(ctx)
        self.pub = ctx.publisher('TrustTable', IdValArray, queue_size=1)
        ctx.subscribe('reward', IdVal, self.on_reward, queue_size=50)
        ctx.subscribe('in/TrustTable', IdValArray, self.on_trust_packet, queue_size=20)
        ctx.timer(1.0 / ctx.param('~trust_rate', low=0.0, low_open=True), self.on_timer)
        # Option: battery level as a second reward source, published on `reward` like
        # any other source, so that the bag records it.
        self.battery = BatteryRewards(option(ctx, 'battery_reward', low=0.0), base)
        self.reward_pub = None
        if self.battery.weight > 0.0:
            self.reward_pub = ctx.publisher('reward', IdVal, queue_size=50)
            ctx.subscribe('states', StateRelay, self.on_state, queue_size=50)

    def on_state(self, msg):
        if msg.id not in self.known or not checks.is_stamp(msg.stamp.to_sec()):
            return self.drops.drop('bad state')
        self.battery.on_state(msg.id, msg.stamp.to_sec(), msg.battery)

    def on_reward(self, msg):
        if msg.id not in self.known or not checks.is_finite(msg.value):
            return self.drops.drop('bad reward')
        self.table.add_reward(msg.id, msg.value, self.ctx.now())

    def on_trust_packet(self, msg):
        ok, reason = validate_idvals(msg.id, idval_pairs(msg), self.known, self.max_entries)
        if not ok:
            return self.drops.drop('TrustTable: ' + reason)
        self.table.contact(msg.id, self.ctx.now())

    def on_timer(self, now):
        if self.reward_pub is not None:
            for agent, value in self.battery.rewards().items():
                self.reward_pub.publish(IdVal(id=agent, value=value))
        self.pub.publish_serialized(idval_array_bytes(self.agent, self.table.table(now)))
