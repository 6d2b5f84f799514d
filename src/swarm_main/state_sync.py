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

import numpy as np

from pagerank_trust.reward import check_k, state_reward
from swarm_runtime import checks
from swarm_runtime.params import check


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
    if not checks.is_agent_id(state.id):
        return False, 'empty id'
    if not checks.is_agent_id(state.sender):
        return False, 'empty sender'
    if known_agents is not None:
        if state.id not in known_agents:
            return False, 'unknown id'
        if state.sender not in known_agents:
            return False, 'unknown sender'
    if not checks.is_stamp(state.stamp, nonnegative=True):
        return False, 'bad stamp'
    if now is not None and state.stamp > float(now) + max_future:
        return False, 'stamp in the future'
    if not all(checks.is_finite(c) for c in state.pos + state.destination):
        return False, 'non-finite position'
    if not checks.is_finite(state.battery):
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

    The neighbours' lists are kept as one matrix: row = neighbour, column = agent,
    -inf = the neighbour lists no stamp for that agent, +inf = not counted (the neighbour's own
    entry, on which it is the authority, and rows of forgotten neighbours). Receiving a list
    rewrites one row, a state or a relay one entry, and the relay choice is one vectorised
    reduction over the matrix: O(N^2) float operations in numpy instead of O(N^2) Python steps
    (about 1.9 ms per call at 101 agents before). Stamps are finite (the node validates every
    received one), so the choice is exactly the one the pairwise loop made.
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
        self._stamps_received = {}   # neighbour -> `now` of its last timestamp list
        self._published = {}         # agent id -> stamp last given out by changed_states()
        self._col = {}               # agent id -> column of _theirs and _ours
        self._ids = []               # column -> agent id
        self._row = {}               # neighbour -> row of _theirs
        self._free_rows = []         # rows of forgotten neighbours (all +inf), reused first
        self._nrows = 0              # rows in use or free: _theirs[:_nrows]
        self._theirs = np.full((4, 4), math.inf)   # stamp a neighbour holds per agent
        self._ours = np.full(4, math.nan)           # our stamp per agent, nan = no state known

    # -- own state --------------------------------------------------------------------------

    def update_local(self, state):
        """Store our own state (from localstatemessage). Its id must be self_id."""
        if state.id != self.self_id:
            raise ValueError("update_local: state id %r is not self_id %r"
                             % (state.id, self.self_id))
        self._store(dataclasses.replace(state, sender=self.self_id))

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
            self._store(state)
        # The sender evidently holds this state, so do not relay it back. Only raise a record
        # that exists: creating a list would make the sender look as if it lacked everything.
        row = self._row.get(state.sender)
        if row is not None and state.id != state.sender:   # its own entry does not count
            col = self._column(state.id)
            if self._theirs[row, col] < state.stamp:
                self._theirs[row, col] = state.stamp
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
        # Columns and the row first: either may grow the matrix (a view taken before would
        # write to the old one).
        index = self._col
        try:
            cols = [index[agent] for agent in stamps]
        except KeyError:   # an agent we have not heard of yet: give it a column
            cols = [self._column(agent) for agent in stamps]
        values = np.fromiter(stamps.values(), float, len(stamps))
        own = self._column(sender)
        row = self._row.get(sender)
        if row is None:
            row = self._row[sender] = self._new_row()
        line = self._theirs[row]
        line[:] = -math.inf          # everything it does not list, it lacks
        line[cols] = values
        line[own] = math.inf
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

    def changed_states(self):
        """Known states sorted by id that changed since the previous call (all the first time):
        for a large swarm's `states`, whose readers keep the newest stamp per agent
        anyway, so resending an unchanged state tells them nothing."""
        out = [self._states[a] for a in sorted(self._states)
               if self._published.get(a) != self._states[a].stamp]
        self._published.update((s.id, s.stamp) for s in out)
        return out

    def state(self, agent):
        """The latest known State of `agent`, or None."""
        return self._states.get(agent)

    def age(self, agent, now):
        """Seconds since the latest known state of `agent` was stamped; inf if none is known."""
        state = self._states.get(agent)
        return math.inf if state is None else float(now) - state.stamp

    def neighbour_stamps(self, neighbour):
        """{agent id: stamp} we believe `neighbour` holds (its last list, raised by what it has
        sent or we relayed since), or None if we keep no list of it."""
        row = self._row.get(neighbour)
        if row is None:
            return None
        line = self._theirs[row]
        return {a: float(line[c]) for a, c in self._col.items() if a != neighbour and line[c] != -math.inf}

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
        if not self._row:
            return self._states.get(self.self_id)
        ncols = len(self._ids)
        theirs = self._theirs[:self._nrows, :ncols]
        ours = self._ours[:ncols]
        # The largest gap per agent is against the neighbour furthest behind on it. An agent we
        # hold no state of is nan (never chosen); one only its own row lists is ours - inf.
        with np.errstate(invalid='ignore'):
            gap = ours - theirs.min(axis=0)
            behind = gap > self.relay_threshold
        if not behind.any():
            return self._states.get(self.self_id)
        best = gap[behind].max()
        best_x = min(self._ids[c] for c in np.flatnonzero(behind & (gap == best)))
        col = self._col[best_x]
        ours_stamp = self._ours[col]
        column = theirs[:, col]
        column[ours_stamp - column > self.relay_threshold] = ours_stamp
        return dataclasses.replace(self._states[best_x], sender=self.self_id)

    # -- internals --------------------------------------------------------------------------

    def _store(self, state):
        self._states[state.id] = state
        col = self._column(state.id)   # first: it may grow self._ours
        self._ours[col] = state.stamp

    def _column(self, agent):
        col = self._col.get(agent)
        if col is None:
            col = self._col[agent] = len(self._ids)
            self._ids.append(agent)
            if col >= self._ours.shape[0]:
                self._grow(self._theirs.shape[0], 2 * col)
            self._theirs[:, col] = -math.inf     # nobody has listed it yet
            for neighbour, row in self._row.items():
                if neighbour == agent:
                    self._theirs[row, col] = math.inf
            for row in self._free_rows:
                self._theirs[row, col] = math.inf
        return col

    def _new_row(self):
        if self._free_rows:
            return self._free_rows.pop()
        row = self._nrows
        self._nrows += 1
        if row >= self._theirs.shape[0]:
            self._grow(2 * row, self._theirs.shape[1])
        return row

    def _grow(self, rows, cols):
        theirs = np.full((rows, cols), math.inf)
        old_rows, old_cols = self._theirs.shape
        theirs[:old_rows, :old_cols] = self._theirs
        self._theirs = theirs
        ours = np.full(cols, math.nan)
        ours[:old_cols] = self._ours
        self._ours = ours

    def _forget_old_lists(self, now):
        if self.stamps_timeout is None:
            return
        for neighbour, received in list(self._stamps_received.items()):
            if received is not None and float(now) - received > self.stamps_timeout:
                row = self._row.pop(neighbour)
                self._theirs[row] = math.inf
                self._free_rows.append(row)
                del self._stamps_received[neighbour]
