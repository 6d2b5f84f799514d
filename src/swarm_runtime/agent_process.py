"""``layout:=agent``: every node class of one agent in one rospy process. No ROS here.

With ``layout:=node`` (the default) every node of every agent is a process of its own; with
``layout:=agent`` one process per agent (``nodes/agent``, started by launch/agent.launch in the
agent's namespace) builds every node class the agent runs, each with its own
``swarm_runtime.ros_runtime.RosContext`` on the one rospy node ``/<agent>/agent``. What stays the
same, so that bags, analysis and the rostests do not change:

* topic names, message types and services: each context resolves its names as the node of the
  same name would (``/<agent>/<topic>``), and rospy connects a process to itself over TCP as it
  connects two processes, so every intra-agent message still goes over a rospy connection (the
  recorder sees it; there is no in-process shortcut, hence no change of ordering or timing
  semantics beyond those of sharing one process);
* private parameters: ``~x`` of node class ``bidding`` is ``/<agent>/bidding/x``, loaded by
  agent.launch from the same config files as in the node layout (test_agent_layout checks the
  two parameter trees are equal key for key);
* one lock per node class around its callbacks, timers, service handlers and constructor
  (each RosContext has its own); two classes of one agent still run in parallel threads;
* readiness: each class sets ``/scenario/ready/<agent>/<class>`` after its own wiring wait, so
  the clock waits for the same names;
* exit status: the first class that ends the process (``ctx.shutdown(code)``: the monitor's 0
  or 1) gives the process its status; a ParamError in any class is its one line and status 2.

Timers. rospy runs every ``rospy.Timer`` in a thread of its own that wakes on every /clock tick
(rospy notifies all of them): with some 20 timers per agent that was ~60 % of an agent
process's CPU (py-spy, 10 AUVs at speed 1), and every oneshot timer (the jittered sends of
auction, authority and taskfeed) started a new thread. In this layout one scheduler thread
per process (``TimerQueue``, driven by ``ros_runtime``) wakes once per tick and fires every
timer that is due, in the order they fall due: a timer fires at the first tick at or after
creation time + k x period, as rospy's does (integer nanoseconds, so the same ticks), at most
once per tick, and is re-based when sim time moves backwards (rospy's ``reset=True``). Timers
of one agent run one after the other, each under its own class's lock; a timer whose callback
raises stops (as a rospy Timer thread dies), the others go on.

What differs, and why it is harmless here. rospy keeps one receive queue per topic per process
(and one send queue per published topic): with two classes subscribed to the same topic the
last ``queue_size`` given would win for both, so ``QueueSizes`` gives every subscriber (and
publisher) of a topic the largest size any class of the process asked for; subscriptions are
made only after every class is built, so that each connection is made with that size. One
message on such a topic is deserialised once and handed to the classes' callbacks one after
the other in rospy's receive thread (each under its own class's lock), where the node layout
would deserialise it once per process.
"""

EXIT_BAD_NODE = 3   # a node class failed to build with anything but a ParamError


def agent_node_names(nodes, agent, base):
    """The node classes agent ``agent`` runs: /scenario/nodes' ``base`` list for BASE, else
    its ``robot`` list (the same lists the clock waits for). KeyError/TypeError if malformed."""
    names = nodes['base'] if agent == base else nodes['robot']
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise TypeError('/scenario/nodes: expected lists of node names, got %r' % (names,))
    return list(names)


class QueueSizes(object):
    """The largest queue size asked for each resolved topic in this process (module docstring).
    ``ask(topic, size)`` records the request and returns the size to use now."""

    def __init__(self):
        self.sizes = {}

    def ask(self, topic, size):
        if size is None:
            return self.sizes.get(topic)
        size = max(size, self.sizes.get(topic, size))
        self.sizes[topic] = size
        return size


class TimerQueue(object):
    """Every timer of one agent process, on sim time in integer nanoseconds (module docstring).
    Not thread-safe: the caller holds a lock around ``add`` and ``next_due``.

    Each timer follows rospy's ``Rate`` (rospy/timer.py) exactly: ``last`` starts at creation;
    the timer is due when now >= last + period; on firing, ``last += period``, and when the
    sleep that ended began more than two periods after the new ``last`` (far behind), ``last``
    jumps to that sleep's start. So a timer behind by a period fires again within the same
    tick, as rospy's thread does (sleeping a negative time returns at once)."""

    LAST, SLEPT, PERIOD, CALLBACK, ONESHOT, ALIVE, SEQ = range(7)

    def __init__(self):
        self.timers = []
        self.seq = 0
        self.clock = None

    def add(self, now_ns, period_ns, callback, oneshot=False):
        """A timer firing ``callback()`` every ``period_ns`` from ``now_ns``; returns its handle."""
        self.seq += 1
        timer = [now_ns, now_ns, period_ns, callback, oneshot, True, self.seq]
        self.timers.append(timer)
        return timer

    def cancel(self, timer):
        timer[self.ALIVE] = False
        self.timers = [t for t in self.timers if t[self.ALIVE]]

    def next_due(self, now_ns):
        """The timer due first at ``now_ns`` (ties: the older one), advanced as rospy's would
        be (call ``timer[TimerQueue.CALLBACK]()``; ``cancel`` it if that fails); None if none."""
        if self.clock is not None and now_ns < self.clock:   # sim time moved backwards: rospy's
            for t in self.timers:                            # Rate re-bases (Timer reset=True)
                t[self.LAST] = t[self.SLEPT] = now_ns
        self.clock = now_ns
        due = [t for t in self.timers if t[self.LAST] + t[self.PERIOD] <= now_ns]
        if not due:
            return None
        timer = min(due, key=lambda t: (t[self.LAST] + t[self.PERIOD], t[self.SEQ]))
        timer[self.LAST] += timer[self.PERIOD]
        if timer[self.SLEPT] - timer[self.LAST] > 2 * timer[self.PERIOD]:
            timer[self.LAST] = timer[self.SLEPT]
        timer[self.SLEPT] = now_ns          # its next sleep starts after this call
        if timer[self.ONESHOT]:
            self.cancel(timer)
        return timer


class ExitStatus(object):
    """The process's exit status: the code of the first class that ended it (0 if none)."""

    def __init__(self):
        self.code = None
        self.by = None

    def shutdown(self, code, by):
        if self.code is None:
            self.code, self.by = code, by

    @property
    def status(self):
        return 0 if self.code is None else self.code
