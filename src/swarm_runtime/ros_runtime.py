"""The rospy runtime: one process per node, and the one start-up path of every node executable.
(With ``layout:=agent`` one process per agent runs every node class of the agent instead:
``main_agent`` below, contract in swarm_runtime.agent_process.)

``main(name)`` (called by the ``nodes/<name>`` shims) does, for every node type:

1. ``rospy.init_node(name)``;
2. builds the node class of ``swarm_runtime.node_table`` with a ``RosContext``; a
   ``ParamError`` prints its one line and exits with status 2 (a launch with ``required="true"``
   then ends loudly instead of running with a bad value);
3. warns once about private parameters the node did not read (``runtime.unread_params``);
4. waits until every ``required`` subscription is connected (``Wiring``, below);
5. sets ``/scenario/ready/<node>``: the clock starts sim time only once every node listens;
6. spins, and exits with the node's exit code (``ctx.shutdown(code)``, e.g. the monitor's 1 for
   MISSION NOT VERIFIED).

``RosContext`` serialises every callback of its node (subscriptions, timers, services, shutdown
hooks and the constructor) with one re-entrant lock, so node classes hold no locks; timers are
created with ``reset=True`` (a clock that restarts would otherwise kill them). This module is the
only one of the package that imports rospy. The clock node runs here too (``run_clock``): it is
the only node that sleeps on wall time.

Why the wiring wait. With some 45 rospy processes starting at once on two cores, a subscriber
now and then never gets connected to a publisher that does exist: rospy does not retry when the
master's update or the TCP handshake fails at start-up. In a measured Test 2 rostest robot3's
bidding was never connected to its own authority's ``taskstatus``; it bid all mission long but
never learned it had won anything, so robot3 completed nothing and the mission stayed
unverified. Nothing in the log said so. ``Wiring.wait`` blocks until every subscription marked
``required`` (its publisher is part of the scenario) has a connection; one still unconnected
after ``retry`` seconds is dropped and made again, which registers it with the master afresh.
The wait runs after the constructor has created the node's publishers (so no two nodes wait for
each other), on wall time (sim time has not started), and gives up loudly after
``/wiring_timeout`` wall seconds (config/scenario.yaml), logging the topics still unconnected.
"""
import functools
import os
import sys
import threading
import time

import rospy

from swarm_runtime import agent_process

from swarm_runtime import diagnostics

from swarm_runtime import node_table
from swarm_runtime.params import ParamError
from swarm_runtime.contract import MISSING, NodeContext, ServiceUnavailable, config_keys, unread_params
from swarm_runtime.rosbytes import with_seq


class Wiring(object):
    """``rospy.Subscriber`` plus a note of the arguments, so that a subscription can be made
    again; ``wait`` blocks until every required one is connected (module docstring).

    ``name``: the node named in log lines (default: the rospy node). ``queue_sizes``: a
    ``swarm_runtime.agent_process.QueueSizes`` shared by every node class of an agent process
    (rospy has one receive queue per topic per process: the largest size asked wins);
    ``defer``: subscribe only on ``connect()`` (the agent process connects once every class
    is built, so that no connection is made with a smaller queue than a later class asks)."""

    def __init__(self, name=None, queue_sizes=None, defer=False):
        self._subs = []   # [spec, subscriber]; spec = (topic, type, callback, args, queue_size, required)
        self.name, self.queue_sizes, self.defer = name, queue_sizes, defer

    def subscribe(self, topic, msg_type, callback, callback_args=None, queue_size=None, required=True):
        spec = (topic, msg_type, callback, callback_args, queue_size, required)
        if self.queue_sizes is not None:
            self.queue_sizes.ask(topic, queue_size)
        entry = [spec, None if self.defer else self._make(spec)]
        self._subs.append(entry)
        return entry[1]

    def connect(self):
        """Make every subscription not made yet (``defer``)."""
        for entry in self._subs:
            if entry[1] is None:
                entry[1] = self._make(entry[0])

    def _make(self, spec):
        topic, msg_type, callback, callback_args, queue_size, _ = spec
        if self.queue_sizes is not None:
            queue_size = self.queue_sizes.ask(topic, queue_size)
        return rospy.Subscriber(topic, msg_type, callback, callback_args, queue_size=queue_size)

    def _who(self):
        return self.name or rospy.get_name()

    @property
    def required(self):
        return any(e[0][5] for e in self._subs)

    def unconnected(self):
        """Resolved names of the required subscriptions without a connection."""
        return [e[1].resolved_name for e in self._subs if e[0][5] and e[1].get_num_connections() == 0]

    def wait(self, timeout=120.0, retry=5.0, poll=0.1):
        """Block (wall time) until every required subscription is connected; see the module
        docstring. Returns the names still unconnected at `timeout` (empty when all are)."""
        self.connect()
        start = time.monotonic()
        since = {id(e): start for e in self._subs}
        while not rospy.is_shutdown():
            now = time.monotonic()
            missing = [e for e in self._subs if e[0][5] and e[1].get_num_connections() == 0]
            if not missing:
                return []
            if now - start > timeout:
                names = [e[1].resolved_name for e in missing]
                rospy.logerr('%s: still not connected after %.0f s: %s', self._who(), timeout, names)
                return names
            for entry in missing:
                if now - since[id(entry)] > retry:
                    rospy.logwarn('%s: %s has no publisher connected yet; subscribing again',
                                  self._who(), entry[1].resolved_name)
                    entry[1].unregister()
                    entry[1] = self._make(entry[0])
                    since[id(entry)] = now
            time.sleep(poll)
        return self.unconnected()


class _Raw(object):
    """The AnyMsg callback of ``subscribe_raw``: checks the connection header's type and
    deserialises, so the node sees ``(msg, nbytes, data)`` or ``(None, error_text, None)``."""

    def __init__(self, msg_class, callback):
        self.msg_class, self.callback = msg_class, callback

    def __call__(self, raw):
        try:
            type_name = raw._connection_header['type']
            if type_name != self.msg_class._type:
                raise ValueError('type %s, expected %s' % (type_name, self.msg_class._type))
            msg = self.msg_class().deserialize(raw._buff)
        except Exception as err:   # untrusted input: the node counts it, never crash here
            return self.callback(None, str(err), None)
        return self.callback(msg, len(raw._buff), bytes(raw._buff))


class _Seq(object):
    __slots__ = ('seq', 'frame_id')

    def __init__(self):
        self.seq, self.frame_id = 0, ''


class _HeaderBytes(rospy.AnyMsg):
    """The bytes of a message with a header: rospy.msg.serialize_message sets ``header.seq``
    (and reads frame_id) before it calls serialize, which writes that seq over the first 4."""
    _has_header = True
    __slots__ = ['header']

    def __init__(self):
        rospy.AnyMsg.__init__(self)
        self.header = _Seq()

    def serialize(self, buff):
        buff.write(with_seq(self._buff, self.header.seq))


def raw_message(data, has_header):
    """Serialised bytes as a message a rospy publisher of their type sends as they are (rospy
    matches an AnyMsg to every publisher's type); with a header, rospy sets its seq in them."""
    msg = _HeaderBytes() if has_header else rospy.AnyMsg()
    msg._buff = data
    return msg


class _Publisher(object):
    """A node class's publisher, in either layout: a publish that races the process's end (the
    topic closed under a timer or callback already running, e.g. when roslaunch stops the nodes)
    is dropped, not a traceback."""

    def __init__(self, pub):
        self.pub = pub

    def publish_serialized(self, data):
        """The bytes go out as they are, in a rospy.AnyMsg (rospy's way to forward a message
        without (de)serialising it); rospy sets a header's seq in them as in any message."""
        self.publish(raw_message(data, self.pub.data_class._has_header))

    def publish(self, msg):
        try:
            self.pub.publish(msg)
        except rospy.ROSException:
            # is_shutdown() turns true only after the hooks that close the topics have run
            if not (rospy.is_shutdown() or rospy.core.is_shutdown_requested()):
                raise


class RosContext(NodeContext):
    """The context of one node class. ``process``: None for a process of its own (the node
    layout); in the agent layout (``main_agent``) the ``AgentProcess`` every class of the agent
    shares. Names are resolved here (``NodeContext.resolve``), not by rospy, so that ``~x`` of
    class ``bidding`` is ``/<agent>/bidding/x`` in either layout (rospy would resolve it against
    the process's node name)."""

    def __init__(self, name, process=None):
        self.name = name
        self.namespace = rospy.get_namespace().strip('/')
        self.read_private = set()
        self.lock = threading.RLock()
        self.process = process
        if process is None:
            self.wiring = Wiring()
        else:
            self.wiring = Wiring(self.full_name, process.sub_queues, defer=True)
        self.exit_code = 0

    def _locked(self, callback):
        if self.process is not None:
            return self._locked_in_agent(callback)

        @functools.wraps(callback)
        def call(*args):
            with self.lock:
                return callback(*args)
        return call

    def _locked_in_agent(self, callback):
        # Once one class (the monitor) has ended the agent's process, rospy closes every topic
        # of the process while the other classes' callbacks still come: they would publish to
        # closed topics (a traceback on the screen). In the node layout those nodes live on
        # until roslaunch stops them; here they stop with the process.
        process = self.process

        @functools.wraps(callback)
        def call(*args):
            with self.lock:
                if process.exit.code is None:
                    return callback(*args)
        return call

    def _lookup(self, resolved_name):
        return rospy.get_param(resolved_name, MISSING)

    def publisher(self, topic, msg_class, latch=False, queue_size=10):
        topic = self.resolve(topic)
        if self.process is not None:
            # One send queue per topic per process: the largest asked wins.
            queue_size = self.process.pub_queues.ask(topic, queue_size)
        return _Publisher(rospy.Publisher(topic, msg_class, queue_size=queue_size, latch=latch))

    def subscribe(self, topic, msg_class, callback, queue_size=10, required=True):
        self.wiring.subscribe(self.resolve(topic), msg_class, self._locked(callback), queue_size=queue_size,
                              required=required)

    def subscribe_raw(self, topic, msg_class, callback, queue_size=100, required=True):
        self.wiring.subscribe(self.resolve(topic), rospy.AnyMsg, _Raw(msg_class, self._locked(callback)),
                              queue_size=queue_size, required=required)

    def service(self, name, srv_class, handler):
        rospy.Service(self.resolve(name), srv_class, self._locked(handler))

    def service_proxy(self, name, srv_class, timeout):
        proxy = rospy.ServiceProxy(self.resolve(name), srv_class)

        def call(*args):
            try:
                proxy.wait_for_service(timeout=timeout)
                return proxy(*args)
            except (rospy.ServiceException, rospy.ROSException) as err:
                raise ServiceUnavailable(str(err))
        return call

    def now(self):
        return rospy.get_time()

    def timer(self, period, callback, oneshot=False):
        locked = self._locked(lambda: callback(rospy.get_time()))
        if self.process is not None:   # one timer thread per agent process (AgentTimers)
            return self.process.timers.add(period, locked, oneshot)
        return rospy.Timer(rospy.Duration(period), lambda _event: locked(), oneshot=oneshot, reset=True)

    def loginfo(self, fmt, *args):
        rospy.loginfo(fmt, *args)

    def logwarn(self, fmt, *args):
        rospy.logwarn(fmt, *args)

    def logerr(self, fmt, *args):
        rospy.logerr(fmt, *args)

    def on_shutdown(self, callback):
        lock = self.lock

        def call():   # always runs, in either layout (not skipped once the process is ending)
            with lock:
                callback()
        rospy.on_shutdown(call)

    def shutdown(self, code=0, reason=''):
        self.exit_code = code
        if self.process is not None:
            self.process.exit.shutdown(code, self.full_name)
        rospy.signal_shutdown(reason or 'shutdown')

    def warn_unread(self, shared):
        """Step 3 of main: one warning per private key no node of the package reads.
        ``shared``: the node's config files that other nodes load too (node_table.shared_config)."""
        present = rospy.get_param(self.full_name, {})   # '~' in the node layout
        if not isinstance(present, dict):
            return []
        keys = config_keys(shared, config_dir()) if shared else set()
        unread = unread_params(present.keys(), self.read_private, keys)
        for key in unread:
            rospy.logwarn('%s: parameter ~%s is not read by this node (misspelt or left over?)',
                          self.full_name, key)
        return unread


def config_dir():
    from swarm_runtime.launch_args import package_dir
    return os.path.join(package_dir(), 'config')


def _fatal(err, name=None):
    name = name or rospy.get_name()
    rospy.logfatal("%s: %s", name, err)
    sys.stderr.write("%s: %s\n" % (name, err))
    sys.exit(2)


def _build(ctx):
    """Steps 2-3 of ``main`` for node ``ctx.name`` of the node table (ParamError propagates);
    returns the node."""
    with ctx.lock:
        diagnostics.attach(ctx)
        ctx.node = node_table.build(ctx.name, ctx)   # the context keeps the node alive while rospy spins
        diagnostics.start(ctx, ctx.node)
    ctx.warn_unread(node_table.shared_config(ctx.name))
    return ctx.node


def main(name):
    """The start-up path of node executable ``name`` (module docstring); does not return."""
    rospy.init_node(name)
    if name == 'clock':
        sys.exit(run_clock())
    ctx = RosContext(name)
    try:
        _build(ctx)
        if ctx.wiring.required:
            ctx.wiring.wait(ctx.param('/wiring_timeout', low=0.0, low_open=True))
    except ParamError as err:
        _fatal(err)
    # Tells the clock this node is wired up, so sim time starts only when everyone listens.
    rospy.set_param('/scenario/ready' + ctx.full_name, True)
    rospy.spin()
    sys.exit(ctx.exit_code)


class AgentProcess(object):
    """What the node classes of one agent process share (swarm_runtime.agent_process)."""

    def __init__(self):
        self.sub_queues = agent_process.QueueSizes()
        self.pub_queues = agent_process.QueueSizes()
        self.exit = agent_process.ExitStatus()
        self.timers = AgentTimers()


class _TimerHandle(object):
    def __init__(self, timers, timer):
        self.timers, self.timer = timers, timer

    def shutdown(self):   # rospy.Timer's
        with self.timers.lock:
            self.timers.queue.cancel(self.timer)


class AgentTimers(object):
    """One thread that fires every timer of an agent process (agent_process.TimerQueue has
    the rules): it waits on rospy's sim-time condition, which rospy notifies on each /clock
    message, instead of one rospy.Timer thread per timer all woken by every tick."""

    def __init__(self):
        self.queue = agent_process.TimerQueue()
        self.lock = threading.Lock()
        self.thread = None

    def add(self, period, callback, oneshot=False):
        period_ns = rospy.Duration(period).to_nsec()   # as rospy.Timer rounds it
        with self.lock:
            return _TimerHandle(self, self.queue.add(rospy.get_rostime().to_nsec(), period_ns, callback, oneshot))

    def start(self):
        self.thread = threading.Thread(target=self.run, name='agent timers', daemon=True)
        self.thread.start()

    def run(self):
        cond = rospy.rostime.get_rostime_cond()
        last = None
        while not rospy.is_shutdown():
            with cond:
                while not rospy.is_shutdown() and rospy.get_rostime().to_nsec() == last:
                    cond.wait(0.5)
                now = rospy.get_rostime().to_nsec()
            last = now
            for _ in range(100000):   # a bound, in case a callback re-arms itself with no delay
                with self.lock:
                    timer = self.queue.next_due(now)
                if timer is None:
                    break
                try:
                    timer[agent_process.TimerQueue.CALLBACK]()
                except Exception:   # rospy's Timer thread would die of it: this timer stops
                    import traceback
                    rospy.logerr('timer callback failed; that timer stops:\n%s', traceback.format_exc())
                    with self.lock:
                        self.queue.cancel(timer)


def main_agent():
    """The start-up path of ``nodes/agent`` (layout:=agent): every node class of the agent
    whose namespace this process runs in, in one rospy node ``/<agent>/agent``
    (swarm_runtime.agent_process has the contract). Does not return."""
    rospy.init_node('agent')
    agent = rospy.get_namespace().strip('/')
    process = AgentProcess()
    process.timers.start()
    contexts = []
    name = rospy.get_name()
    try:
        names = agent_process.agent_node_names(rospy.get_param('/scenario/nodes'), agent,
                                               rospy.get_param('/base_name'))
        for name in names:
            ctx = RosContext(name, process)
            name = ctx.full_name
            _build(ctx)
            contexts.append(ctx)
        name = rospy.get_name()
        timeout = contexts[0].param('/wiring_timeout', low=0.0, low_open=True) if contexts else 0.0
    except ParamError as err:
        _fatal(err, name)
    except Exception:   # not exit 1: that is the monitor's MISSION NOT VERIFIED (run_scenario)
        import traceback
        traceback.print_exc()
        sys.stderr.write('%s: failed to start (the traceback is above)\n' % name)
        sys.exit(agent_process.EXIT_BAD_NODE)
    for ctx in contexts:   # every class is built: subscribe with the largest queue sizes
        ctx.wiring.connect()
    for ctx in contexts:
        if ctx.wiring.required:
            ctx.wiring.wait(timeout)
        rospy.set_param('/scenario/ready' + ctx.full_name, True)
    rospy.loginfo('%s: %d node classes ready: %s', rospy.get_name(), len(contexts),
                  ' '.join(c.name for c in contexts))
    rospy.spin()
    sys.exit(process.exit.status)


# -- the clock: the only node that sleeps on wall time ----------------------------------------

def unrecorded_topics(system_state, recorder):
    """Topics someone publishes that ``recorder`` (rosbag record -a) does not subscribe to yet.

    ``system_state``: the master's getSystemState() answer [publishers, subscribers, services],
    each a list of (topic, [node names]).
    """
    publishers, subscribers = system_state[0], system_state[1]
    recorded = {topic for topic, nodes in subscribers if recorder in nodes}
    return sorted(topic for topic, nodes in publishers
                  if topic not in recorded and any(n != recorder for n in nodes))


def wait_for_nodes(ready_names, registered_names, timeout, idle=None):
    """Block (wall time) until the named nodes are ready; False on timeout.

    ready_names have set /scenario/ready/<node> (``main``, after wiring their topics);
    registered_names (rosbag record) must then be registered with the master and subscribed to
    every topic published by then. Once the ready names are all there, ``/scenario/nodes_ready``
    is set: the recorder (scripts/record_when_ready) starts on it, because ``rosbag record -a``
    looks for topics once at start and then only on a sim-time timer, frozen until we start;
    a recorder that started with the nodes left the first 7-90 s of sim time out of the bag.
    """
    import rosgraph
    deadline = time.time() + timeout
    master = rosgraph.Master(rospy.get_name())
    rospy.set_param('/scenario/nodes_ready', False)   # a long-lived master may hold an old True
    announced = False
    while not rospy.is_shutdown():
        missing = [n for n in ready_names if not rospy.has_param('/scenario/ready' + n)]
        if not missing and not announced:
            rospy.set_param('/scenario/nodes_ready', True)   # scripts/record_when_ready starts now
            announced = True
        if registered_names and not missing:
            state = master.getSystemState()
            registered = {n for kind in state for _, nodes in kind for n in nodes}
            missing += [n for n in registered_names if n not in registered]
            for recorder in registered_names:
                if recorder in registered:
                    missing += ['%s (not yet recording %s)' % (recorder, t)
                                for t in unrecorded_topics(state, recorder)[:3]]
        if not missing:
            return True
        if time.time() > deadline:
            rospy.logerr('clock: still waiting for %s after %.0f s; starting anyway', missing, timeout)
            return False
        if idle is not None:
            idle()
        time.sleep(0.2)
    return True


def run_clock():
    """The live clock (swarm_main.nodes.clock has its contract): wait for every node, then
    publish /clock in steps of ~step sim s, speed/step ticks per wall second. Returns the exit
    status: 2 on a bad parameter; at ~duration the verdict's (Clock.end_status: 0 MISSION
    VERIFIED, 1 not verified); 0 when shut down from outside (the monitor ended the run first);
    3 if the loop raised (not 1, which would read as MISSION NOT VERIFIED)."""
    from rosgraph_msgs.msg import Clock as ClockMsg
    from std_msgs.msg import String

    ctx = RosContext(node_table.CLOCK)
    try:
        clock = _build(ctx)
    except ParamError as err:
        sys.stderr.write('clock: %s\n' % err)
        return 2
    try:
        return _clock_loop(ctx, clock, ClockMsg, String)
    except Exception:
        import traceback
        traceback.print_exc()
        sys.stderr.write('clock: failed (the traceback is above)\n')
        return agent_process.EXIT_BAD_NODE


def _clock_loop(ctx, clock, ClockMsg, String):
    """run_clock's wall-time loop; returns the exit status."""
    schedule = clock.schedule
    pub = rospy.Publisher('/clock', ClockMsg, queue_size=1)
    progress = rospy.Publisher('/scenario/progress', String, queue_size=1, latch=True)
    # 1 ns, not 0, and again while we wait (a late subscriber such as the recorder must get
    # one): roscpp treats sim time 0 as "not yet valid", and rosbag record waits for a valid
    # time before it subscribes to anything, so with 0 it recorded nothing until sim time ran.
    # No node acts on 1 ns (every timer's first period is >= the clock step).
    def hold_at_start():
        pub.publish(ClockMsg(clock=rospy.Time(0, 1)))
    hold_at_start()
    wall_wait = time.time()
    wait_for_nodes(clock.wait_for, clock.wait_for_registered, clock.wait_timeout, idle=hold_at_start)
    rospy.loginfo('clock: %d nodes ready after %.1f s wall; running at %.1fx, %.3f s sim per tick',
                  len(clock.wait_for), time.time() - wall_wait, schedule.speed, schedule.sim_step)
    wall_start = last_report = last_log = time.time()
    while not rospy.is_shutdown():
        delay = schedule.next_wall_due(wall_start) - time.time()
        if delay > 0:
            time.sleep(delay)
        now = schedule.tick()
        pub.publish(ClockMsg(clock=rospy.Time.from_sec(now)))
        wall = time.time()
        if wall - last_report >= 1.0:
            last_report = wall
            with ctx.lock:
                line = clock.progress_line(now, now / max(wall - wall_start, 1e-9))
            progress.publish(String(data=line))
            if clock.progress_period and wall - last_log >= clock.progress_period:
                last_log = wall
                rospy.loginfo('progress: %s', line)
        if clock.duration and now >= clock.duration:
            rospy.loginfo('clock: reached duration %.1f s sim in %.1f s wall (real-time factor %.2f)',
                          now, wall - wall_start, now / max(wall - wall_start, 1e-9))
            with ctx.lock:
                return clock.end_status()
    return 0
