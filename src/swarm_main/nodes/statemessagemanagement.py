"""statemessagemanagement (thesis 7.2, 7.3.1, B.1.5): state synchronisation and trust rewards.

Keeps the latest known state of every agent, broadcasts our timestamp list, and sends one state
at a time: a state a neighbour lacks (its list is older than ours by more than the threshold,
largest gap first), otherwise our own. Every state received earns its sender a reward.

Subscribes: state (StateRelay, ours), in/state (StateRelay), in/statestamp (IdStampArray);
  bad messages from other agents are dropped and counted.
Publishes:  out/state (StateRelay), out/statestamp (IdStampArray), states (StateRelay, every
  known state, stamps unchanged so a consumer sees its age), reward (IdVal, the sender's reward)
Parameters (config/state_sync.yaml): ~send_rate, ~statestamp_rate, ~states_rate (Hz sim),
  ~relay_threshold (s), ~reward_k (0.5 < K < 1), ~max_entries, ~stamps_timeout (s: a neighbour
  whose timestamp list is older is no longer relayed to), ~states_all_up_to (agents: with more,
  `states` carries only the states that changed since its last publish); agent_name. A mode file
  may override ~relay_threshold and ~stamps_timeout (config/options/field_timing.yaml).
"""
from adaptive_autonomy.msg import IdStampArray, IdVal, StateRelay
from pagerank_trust.validation import validate_stamps
from swarm_main.convert import stamp_array_bytes, stamp_pairs, state_bytes, state_record
from swarm_runtime.nodeutil import DropCounter, agent_set, scenario_nodes
from swarm_runtime.options import option
from swarm_main.state_sync import StateTable, validate_state


class StateMessageManagement(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        base, _, self.known = agent_set(ctx)
        nodes = scenario_nodes(ctx)
        self.max_entries = ctx.param('~max_entries', kind=int, low=1)
        # Many agents: with more agents than this, `states` carries only the states that changed
        # (its readers keep the newest stamp per agent; (N+1)^2 copies a second told them nothing).
        self.changed_only = len(self.known) > ctx.param('~states_all_up_to', kind=int, low=1)
        self.table = StateTable(self.agent, option(ctx, 'relay_threshold', low=0.0), ctx.param('~reward_k'),
                                stamps_timeout=option(ctx, 'stamps_timeout', low=0.0, low_open=True))
        self.drops = DropCounter(ctx)
        self.out_state = ctx.publisher('out/state', StateRelay, queue_size=1)
        self.out_stamps = ctx.publisher('out/statestamp', IdStampArray, queue_size=1)
        self.states_pub = ctx.publisher('states', StateRelay, queue_size=len(self.known))
        self.reward_pub = ctx.publisher('reward', IdVal, queue_size=10)
        kind = 'base' if self.agent == base else 'robot'
        channel = 'globalsync' in nodes['global']
        ctx.subscribe('state', StateRelay, self.on_local, queue_size=1,
                      required='localstatemessage' in nodes[kind])
        ctx.subscribe('in/state', StateRelay, self.on_state, queue_size=20, required=channel)
        ctx.subscribe('in/statestamp', IdStampArray, self.on_stamps, queue_size=20, required=channel)
        for rate_name, callback in (('~send_rate', self.send_state), ('~statestamp_rate', self.send_stamps),
                                    ('~states_rate', self.publish_states)):
            ctx.timer(1.0 / ctx.param(rate_name, low=0.0, low_open=True), callback)

    def on_local(self, msg):
        self.table.update_local(state_record(msg))

    def on_state(self, msg):
        try:
            state = state_record(msg)
        except (ValueError, TypeError):
            return self.drops.drop('malformed state')
        now = self.ctx.now()
        ok, reason = validate_state(state, self.known, now=now)
        if not ok:
            return self.drops.drop('state: ' + reason)
        result = self.table.receive(state, now)
        if result is not None:
            self.reward_pub.publish(IdVal(id=result[0], value=result[1]))

    def on_stamps(self, msg):
        pairs = stamp_pairs(msg)
        now = self.ctx.now()
        ok, reason = validate_stamps(msg.sender, pairs, self.known, self.max_entries, now=now)
        if not ok:
            return self.drops.drop('statestamp: ' + reason)
        self.table.receive_stamps(msg.sender, dict(pairs), now)

    def send_state(self, now):
        state = self.table.next_outgoing(now)
        if state is not None:
            self.out_state.publish_serialized(state_bytes(state))

    def send_stamps(self, now):
        stamps = self.table.stamps()
        if stamps:
            self.out_stamps.publish_serialized(stamp_array_bytes(self.agent, now, stamps))

    def publish_states(self, _now):
        for state in (self.table.changed_states() if self.changed_only else self.table.states()):
            self.states_pub.publish_serialized(state_bytes(state))
