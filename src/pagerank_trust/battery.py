"""Battery level as a second source of trust rewards (thesis 9.2, 9.5: subjective trust; improved mode,
option 6; not in the thesis's implementation).

Every agent knows the others' states (state synchronisation, 7.2), and a state carries the
agent's battery level in percent. ``BatteryRewards`` keeps the newest level per agent (by the
state's stamp) and, once per trust period, gives each robot a reward of
``weight * clamp(level, 0, 100) / 100``: a robot with a full battery earns ``weight`` per period,
a flat one nothing, so a robot whose battery runs low loses trust and with it PageRank (its
authority). BASE has no battery and gets no battery reward (it has base_trust). Rewards flow
through the trust table like state rewards: they expire and count only while in contact.
"""
from swarm_runtime import checks


class BatteryRewards:
    def __init__(self, weight, base_id='BASE'):
        if not checks.is_finite(weight) or weight < 0:
            raise ValueError('weight must be finite and >= 0, got %r' % (weight,))
        self.weight = float(weight)
        self.base_id = base_id
        self._levels = {}          # agent -> (stamp, level)

    def on_state(self, agent, stamp, level):
        """A state of `agent` stamped `stamp` with battery `level` %; older states are ignored."""
        if agent == self.base_id or not checks.is_finite(level):
            return
        old = self._levels.get(agent)
        if old is None or stamp > old[0]:
            self._levels[agent] = (float(stamp), float(level))

    def rewards(self):
        """{agent: reward} for this trust period, ascending agent names."""
        if self.weight <= 0.0:
            return {}
        return {a: self.weight * min(100.0, max(0.0, lv)) / 100.0
                for a, (_, lv) in sorted(self._levels.items())}
