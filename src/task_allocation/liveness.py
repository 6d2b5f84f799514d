"""Owner liveness (faults, option ``recovery``): when may an agent give a silent owner's tasks
back to the market? No ROS; times are sim seconds passed in.

In the thesis a task stays with its owner until the owner completes or re-auctions it, so a lost
robot keeps its unfinished tasks for ever and the mission is never verified. With recovery on,
every agent watches the states it hears (its ``states`` topic carries every known agent's latest
state, direct or relayed, with the stamp its originator gave it):

* ``heard(agent, stamp, now)``: a state of ``agent`` stamped ``stamp``; the newest stamp counts
  (a stamp from the future counts as ``now``: the sender is untrusted).
* An owner is **silent** at ``now`` when its newest stamp (or, for an agent never heard, the
  start of the watch) is more than ``timeout`` old.
* This agent is **in contact** at ``now`` when some other agent's newest stamp is at most
  ``contact_window`` old. Contact must have lasted ``settle`` seconds without a break (checked
  at each ``update``) before any release.
* ``lost_owners(owners, now)``: the owners, other than this agent, that are silent while this
  agent has been in contact for ``settle`` s; [] otherwise.

Why the contact rule: an agent whose own modem is quiet (a blackout of BASE, of every link, or
of the agent itself) hears nobody, and every owner goes silent at once. It must not release every
robot's tasks on its own authority (and its own auction would then hand them all to itself). Only
an agent that still hears others has evidence that *this* owner, not its own modem, is gone. The
settle time covers the end of a blackout: states come back one agent at a time, and the first
one heard must not make the others (whose states are a second behind) look lost.
"""


class OwnerLiveness:
    """Liveness watch of agent ``self_id``; see the module docstring."""

    def __init__(self, self_id, timeout, contact_window, settle, start=0.0):
        self.self_id = self_id
        self.timeout = float(timeout)
        self.contact_window = float(contact_window)
        self.settle = float(settle)
        self.start = float(start)
        self.last = {}              # agent -> newest state stamp heard
        self.contact_since = None   # start of the current unbroken contact, or None

    def heard(self, agent, stamp, now):
        if agent == self.self_id:
            return
        stamp = min(float(stamp), float(now))
        if stamp > self.last.get(agent, float('-inf')):
            self.last[agent] = stamp

    def age(self, agent, now):
        """Seconds since the newest state of ``agent`` (since the start if never heard)."""
        return now - self.last.get(agent, self.start)

    def in_contact(self, now):
        return any(now - t <= self.contact_window for a, t in self.last.items() if a != self.self_id)

    def update(self, now):
        """Call periodically (the node: once a sim second) to follow contact over time."""
        if not self.in_contact(now):
            self.contact_since = None
        elif self.contact_since is None:
            self.contact_since = now

    def silent(self, agent, now):
        return self.age(agent, now) > self.timeout

    def may_release(self, now):
        return self.contact_since is not None and now - self.contact_since >= self.settle

    def lost_owners(self, owners, now):
        """The owners among ``owners`` whose tasks this agent may release at ``now``, sorted."""
        if not self.may_release(now):
            return []
        return sorted(o for o in set(owners) if o != self.self_id and self.silent(o, now))
