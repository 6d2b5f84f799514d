"""State synchronisation between swarm members (thesis 7.2, B.1.5 statemessagemanagement).

Each agent keeps the latest known state of every agent (itself included) and broadcasts the list
of their timestamps. When a neighbour's list shows that it lacks a state we hold, or holds one
older than ours by more than `relay_threshold` seconds, we relay our newer copy (largest age
difference first); otherwise we send our own local state. Every state received from a neighbour
earns that neighbour a trust reward (7.3.1), returned to the caller for publishing on `reward`.

Plain Python: time is passed in as `now` (float seconds), messages as `State` values.
"""
import dataclasses
import math

from pagerank_trust.reward import check_k, state_reward
from swarm_main.params import check


@dataclasses.dataclass(frozen=True)
class State:
    """One agent's state (the StateRelay message).

    id: whose state it is. sender: who put it on the channel (differs from id when relayed).
    stamp: when the state was sampled, float seconds. pos/destination: (x, y, z). task: the task
    being worked on, -1 for none.
    """
    id: str
    stamp: float
    battery: int
    pos: tuple
    destination: tuple
    task: int
    sender: str = ''

    def __post_init__(self):
        # Normalise so that states built from ROS messages or lists compare and hash alike.
        object.__setattr__(self, 'stamp', float(self.stamp))
        for name in ('pos', 'destination'):
            value = tuple(float(c) for c in getattr(self, name))
            if len(value) != 3:
                raise ValueError("State.%s must have 3 coordinates, got %r" % (name, value))
            object.__setattr__(self, name, value)


def validate_state(state, known_agents=None, now=None, max_future=60.0):
    """Check a State received from another agent: return (ok, reason); reason is '' when ok.

    Rejects empty id or sender, ids/senders outside `known_agents` (when given), a non-finite or
    negative stamp, a stamp more than `max_future` seconds after `now` (when given), and
    non-finite coordinates or battery.
    """
    if not isinstance(state.id, str) or not state.id:
        return False, 'empty id'
    if not isinstance(state.sender, str) or not state.sender:
        return False, 'empty sender'
    if known_agents is not None:
        if state.id not in known_agents:
            return False, 'unknown id'
        if state.sender not in known_agents:
            return False, 'unknown sender'
    if not math.isfinite(state.stamp) or state.stamp < 0.0:
        return False, 'bad stamp'
    if now is not None and state.stamp > float(now) + max_future:
        return False, 'stamp in the future'
    if not all(math.isfinite(c) for c in state.pos + state.destination):
        return False, 'non-finite position'
    try:
        if not math.isfinite(float(state.battery)):
            return False, 'non-finite battery'
    except (TypeError, ValueError):
        return False, 'non-finite battery'
    return True, ''


class StateTable:
    """Latest known state per agent, neighbours' timestamp lists, and the relay rule.

    relay_threshold: seconds; a neighbour's stamp for agent X triggers a relay of X when ours is
        newer by strictly more than this (or the neighbour lists no X at all).
    reward_k: K of the 7.3.1 reward, 0.5 < K < 1.
    stamps_timeout: optional seconds; a neighbour's timestamp list not refreshed for longer than
        this is forgotten (the neighbour has probably left range), so we stop relaying to it.
        None (default) keeps lists forever.
    """

    def __init__(self, self_id, relay_threshold, reward_k, stamps_timeout=None):
        if not isinstance(self_id, str) or not self_id:
            raise ValueError("self_id must be a non-empty string, got %r" % (self_id,))
        self.self_id = self_id
        self.relay_threshold = check('relay_threshold', relay_threshold, float, low=0.0)
        self.reward_k = check_k(reward_k)
        self.stamps_timeout = (None if stamps_timeout is None else
                               check('stamps_timeout', stamps_timeout, float, low=0.0))
        self._states = {}            # agent id -> State (latest known)
        self._neighbour_stamps = {}  # neighbour -> {agent id: stamp we believe it holds}
        self._stamps_received = {}   # neighbour -> `now` of its last timestamp list

    # -- own state --------------------------------------------------------------------------

    def update_local(self, state):
        """Store our own state (from localstatemessage). Its id must be self_id."""
        if state.id != self.self_id:
            raise ValueError("update_local: state id %r is not self_id %r"
                             % (state.id, self.self_id))
        self._states[self.self_id] = dataclasses.replace(state, sender=self.self_id)

    # -- from neighbours --------------------------------------------------------------------

    def receive(self, state, now):
        """Take a state heard on in/state at time `now`; return (sender, reward) or None.

        States about ourselves, and our own transmissions echoed back, are ignored (None): we
        are the authority on our own state and no agent rewards itself. Otherwise the sender is
        rewarded with dt_now = now - stamp and dt_old = stamp - our stamp for state.id (inf if
        unknown), and the state is stored only if strictly newer than ours.
        """
        if state.id == self.self_id or state.sender == self.self_id:
            return None
        known = self._states.get(state.id)
        known_stamp = None if known is None else known.stamp
        value = state_reward(state.stamp, known_stamp, now, self.reward_k)
        if known is None or state.stamp > known.stamp:
            self._states[state.id] = state
        # The sender evidently holds this state, so do not relay it back. Only raise a record
        # that exists: creating a list would make the sender look as if it lacked everything.
        their = self._neighbour_stamps.get(state.sender)
        if their is not None and their.get(state.id, -math.inf) < state.stamp:
            their[state.id] = state.stamp
        return state.sender, value

    def receive_stamps(self, sender, stamps, now=None):
        """Remember neighbour `sender`'s timestamp list (in/statestamp): {agent id: stamp}.

        Replaces the previous list from that sender. `now` is needed only with stamps_timeout.
        Our own list echoed back is ignored.
        """
        if sender == self.self_id:
            return
        if self.stamps_timeout is not None and now is None:
            raise ValueError("receive_stamps: now is required when stamps_timeout is set")
        self._neighbour_stamps[sender] = {agent: float(stamp) for agent, stamp in stamps.items()}
        self._stamps_received[sender] = None if now is None else float(now)

    # -- outputs ----------------------------------------------------------------------------

    def stamps(self):
        """{agent id: stamp} of every known state, ours included (for out/statestamp)."""
        return {agent: state.stamp for agent, state in self._states.items()}

    def states(self, now=None, max_age=None):
        """Known states sorted by id (for `states`); with max_age, only those no older than it."""
        if max_age is None:
            return [self._states[a] for a in sorted(self._states)]
        if now is None:
            raise ValueError("states: max_age needs now")
        return [self._states[a] for a in sorted(self._states) if self.age(a, now) <= max_age]

    def state(self, agent):
        """The latest known State of `agent`, or None."""
        return self._states.get(agent)

    def age(self, agent, now):
        """Seconds since the latest known state of `agent` was stamped; inf if none is known."""
        state = self._states.get(agent)
        return math.inf if state is None else float(now) - state.stamp

    def next_outgoing(self, now):
        """The State to send on out/state now, with sender = self_id; None if we know nothing.

        Picks, over all neighbours' last lists and all agents X we know (except the neighbour's
        own entry, on which it is the authority), the largest difference between our stamp for X
        and the neighbour's (a missing entry counts as infinite) that exceeds relay_threshold;
        ties go to the smallest agent id. After choosing X, every neighbour that was behind on X
        is recorded as now holding our stamp: out/state is a broadcast, so one relay serves all
        of them, and it is not resent until a neighbour's next list says it still lacks X.
        Without any such X the local state is sent.
        """
        self._forget_old_lists(now)
        best_x, best_diff = None, None
        for neighbour, their in self._neighbour_stamps.items():
            for x, ours in self._states.items():
                diff = self._stamp_gap(neighbour, their, x, ours)
                if diff is None:
                    continue
                if best_x is None or diff > best_diff or (diff == best_diff and x < best_x):
                    best_x, best_diff = x, diff
        if best_x is None:
            return self._states.get(self.self_id)
        ours = self._states[best_x]
        for neighbour, their in self._neighbour_stamps.items():
            if self._stamp_gap(neighbour, their, best_x, ours) is not None:
                their[best_x] = ours.stamp
        return dataclasses.replace(ours, sender=self.self_id)

    # -- internals --------------------------------------------------------------------------

    def _stamp_gap(self, neighbour, their, x, ours):
        """How much newer our state of x is than neighbour's, if beyond the threshold, else None."""
        if x == neighbour:
            return None
        theirs = their.get(x)
        diff = math.inf if theirs is None else ours.stamp - theirs
        return diff if diff > self.relay_threshold else None

    def _forget_old_lists(self, now):
        if self.stamps_timeout is None:
            return
        for neighbour, received in list(self._stamps_received.items()):
            if received is not None and float(now) - received > self.stamps_timeout:
                del self._neighbour_stamps[neighbour]
                del self._stamps_received[neighbour]
