"""One agent's trust in the others (thesis 7.3, B.3.2 trust).

Trust is the sum of recent rewards an agent has earned (7.3: a reward "expires once it is older
than a certain amount of time", default 30 s), given only while there is direct contact with that
agent (7.3: "trust is only given out if there is a direct link of contact"; B.3.2 "external contact
timeout", default 5 s). The dummy agent BASE, the human operator, always receives a constant extra
amount so that the operator keeps some authority and an agent with no rewards still has a
non-empty table (7.3.2). The table is normalised to sum 1 before PageRank.

Option (improved mode, not the thesis): ``contact_fade`` > 0 makes trust continuous in time. While in
contact (last trust packet at most contact_timeout ago) an agent's trust is the thesis's; after
that it is multiplied by 1 - (age - contact_timeout) / contact_fade, reaching 0 at age
contact_timeout + contact_fade, instead of dropping to 0 at once (thesis 9.1's discontinuity).

Boundaries are inclusive: a reward of age exactly `reward_expiration`, and a contact exactly
`contact_timeout` ago, still count; they lapse at the first instant after.
"""
import collections
import math

from swarm_runtime import checks
from swarm_runtime.params import check


class TrustTable:
    """Rewards and contacts of one agent, and the normalised trust table they give.

    self_id: this agent; it never trusts itself.
    reward_expiration: seconds a reward counts for (inclusive); inf = never expires.
    contact_timeout: seconds after the last trust packet exchanged with an agent during which its
        rewards count (inclusive); inf = contact never lapses.
    base_id, base_trust: the operator's dummy agent and the constant (un-normalised) trust every
        other agent gives it, contact or not. base_trust = 0 disables it.
    """

    def __init__(self, self_id, reward_expiration=30.0, contact_timeout=5.0, base_id='BASE',
                 base_trust=1.0, contact_fade=0.0):
        if not isinstance(self_id, str) or not self_id:
            raise ValueError("self_id must be a non-empty string, got %r" % (self_id,))
        if not isinstance(base_id, str) or not base_id:
            raise ValueError("base_id must be a non-empty string, got %r" % (base_id,))
        self.self_id = self_id
        self.reward_expiration = check('reward_expiration', reward_expiration, float, low=0.0,
                                       allow_inf=True)
        self.contact_timeout = check('contact_timeout', contact_timeout, float, low=0.0,
                                     allow_inf=True)
        self.base_id = base_id
        self.contact_fade = check('contact_fade', contact_fade, float, low=0.0)
        self.base_trust = check('base_trust', base_trust, float, low=0.0)
        self._rewards = collections.defaultdict(collections.deque)  # agent -> deque[(t, value)]
        self._last_contact = {}                                      # agent -> t

    def add_reward(self, agent, value, now):
        """Record a reward of `value` for `agent` earned at `now`. Rewards to self are ignored.

        value must be finite (ValueError otherwise). Negative values are accepted so that other
        trust sources can take trust away; an agent's total is floored at 0 in table().
        """
        if not checks.is_finite(value):
            raise ValueError("add_reward: value must be finite, got %r" % (value,))
        value = float(value)
        if agent == self.self_id:
            return
        self._rewards[agent].append((float(now), value))

    def contact(self, agent, now):
        """A trust packet (TrustTable message) was exchanged with `agent` at `now`."""
        if agent == self.self_id:
            return
        now = float(now)
        if now > self._last_contact.get(agent, -math.inf):
            self._last_contact[agent] = now

    def in_contact(self, agent, now):
        """True if a trust packet was exchanged with `agent` at most contact_timeout ago."""
        last = self._last_contact.get(agent)
        return last is not None and float(now) - last <= self.contact_timeout

    def contact_weight(self, agent, now):
        """Factor of an agent's trust at `now`: 1 in contact, 0 without contact; with contact_fade
        > 0 it falls linearly from 1 to 0 over contact_fade s after the timeout."""
        last = self._last_contact.get(agent)
        if last is None:
            return 0.0
        late = float(now) - last - self.contact_timeout
        if late <= 0.0:
            return 1.0
        if self.contact_fade <= 0.0:
            return 0.0
        return max(0.0, 1.0 - late / self.contact_fade)

    def raw(self, now):
        """{agent: un-normalised trust} at `now`: unexpired rewards of contacted agents, plus
        base_trust for BASE. Zero entries are left out. Expired rewards are discarded."""
        now = float(now)
        totals = {}
        for agent, rewards in list(self._rewards.items()):
            # Rewards normally arrive in time order, so drop expired ones from the left to bound
            # memory; the sum still filters by age in case one arrived out of order.
            while rewards and now - rewards[0][0] > self.reward_expiration:
                rewards.popleft()
            if not rewards:
                del self._rewards[agent]
                continue
            weight = self.contact_weight(agent, now)
            if weight > 0.0:
                totals[agent] = weight * sum(v for t, v in rewards if now - t <= self.reward_expiration)
        if self.self_id != self.base_id and self.base_trust > 0.0:
            totals[self.base_id] = totals.get(self.base_id, 0.0) + self.base_trust
        return {agent: v for agent, v in totals.items() if v > 0.0}

    def table(self, now):
        """{agent: trust} normalised to sum 1 at `now`; {} when nobody is trusted at all."""
        totals = self.raw(now)
        total = sum(totals.values())
        if total <= 0.0:
            return {}
        return {agent: v / total for agent, v in totals.items()}
