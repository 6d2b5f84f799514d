"""The one interface between a node class and its middleware (no ROS in here).

Every node of the package is a class in an importable module (``<package>/nodes/<node>.py``,
listed in ``swarm_runtime.node_table``) whose constructor takes one ``NodeContext`` and nothing
else. The node reads its parameters, creates its publishers, subscriptions, services and timers
through the context, and never imports rospy. Three runtimes implement the context:

* ``swarm_runtime.ros_runtime``: rospy, one process per node (``nodes/<node>`` shims), the only
  module of the package that imports rospy;
* ``swarm_runtime.batch``: every node of a scenario in one process on a discrete-event clock, no
  master, deterministic;
* ``swarm_runtime.fake_runtime.FakeContext``: unit tests drive a node by hand.

Names, as in ROS: ``'~x'`` is private to the node (``/<ns>/<node>/x``), ``'x'`` is relative to
the node's namespace (``/<ns>/x``), ``'/x'`` is global. Topic names and parameter names resolve the
same way (``resolve``). Messages are the genpy classes (``adaptive_autonomy.msg``,
``std_msgs.msg``, ...); time fields are built with ``genpy.Time.from_sec`` (``swarm_main.convert``).
A callback must not modify a message it received: a runtime may hand the same object to several
subscribers.

Time is sim time in float seconds (``now()``); timers fire on sim time. Node classes hold no
threads; the rospy runtime serialises every callback of one node (subscriptions, timers,
services, shutdown hooks, and the constructor itself) with one lock, so node code needs no
locks of its own.

Parameters. Defaults live only in config/*.yaml: ``param`` and ``raw_param`` raise
``ParamError`` (one line naming the parameter) when a parameter is missing. The context records
the private (``~``) keys a node reads; after construction the runtime warns once about every
key in the node's private namespace that the node did not read and that is not a key of one of
the config files the node shares with other nodes (``swarm_runtime.node_table.shared_config``, see
``unread_params``).
"""
import os

import yaml

from swarm_runtime import params

MISSING = object()
# The one default a node may give in code: ``rosparam load`` stores nothing for an empty
# mapping (``fixed_positions: {}`` in config/channel.yaml), so "absent" is how the parameter
# server spells the yaml's ``{}``. Only for keys whose config/ value is ``{}``.
EMPTY_MAPPING = {}
PARAM_MISSING = "parameter %s: missing (no default in config/)"


class ServiceUnavailable(Exception):
    """A service call found no server (or the server failed)."""


def resolve(name, namespace, node_name):
    """The global name of topic or parameter ``name`` for node ``node_name`` in ``namespace``."""
    ns = '/' + namespace.strip('/') if namespace.strip('/') else ''
    if name.startswith('/'):
        return name
    if name.startswith('~'):
        return '%s/%s/%s' % (ns, node_name, name[1:].lstrip('/'))
    return '%s/%s' % (ns, name)


class NodeContext(object):
    """What a node may ask of its runtime. Subclasses implement ``_lookup`` and every method
    that raises NotImplementedError; parameter access, throttled warnings and the record of
    private keys read are shared here.

    Attributes: ``name`` (node name, e.g. ``'mypagerank'``), ``namespace`` (e.g. ``'robot1'``,
    ``''`` for global nodes), ``full_name`` (``'/robot1/mypagerank'``), ``read_private`` (set of
    the first path element of every ``~`` parameter the node asked for).
    """
    name = ''
    namespace = ''

    @property
    def full_name(self):
        return '/' + '/'.join(p for p in (self.namespace.strip('/'), self.name) if p)

    def resolve(self, name):
        return resolve(name, self.namespace, self.name)

    # -- parameters -----------------------------------------------------------------------
    def _lookup(self, resolved_name):
        """The value of global parameter ``resolved_name``, or MISSING."""
        raise NotImplementedError

    def _note(self, name):
        if name.startswith('~'):
            if not hasattr(self, 'read_private'):
                self.read_private = set()
            self.read_private.add(name[1:].lstrip('/').split('/')[0])

    def param(self, name, **check):
        """The value of parameter ``name``, checked with ``swarm_runtime.params.check(**check)``
        (default kind float). A missing parameter raises ParamError naming it."""
        return params.check(name, self.raw_param(name), **check)

    def raw_param(self, name, default=MISSING):
        """The unchecked value (lists, dicts, strings); ParamError when missing and no default.
        ``raw_param`` has the signature of ``rospy.get_param``, so it can be passed as a getter
        (``swarm_runtime.roster.agent_names(ctx.raw_param)``)."""
        self._note(name)
        value = self._lookup(self.resolve(name))
        if value is MISSING:
            if default is MISSING:
                raise params.ParamError(PARAM_MISSING % name)
            return default
        return value

    def has_param(self, name):
        self._note(name)
        return self._lookup(self.resolve(name)) is not MISSING

    # -- topics and services --------------------------------------------------------------
    def publisher(self, topic, msg_class, latch=False, queue_size=10):
        """An object with ``publish(msg)`` and ``publish_serialized(data)``: a message of
        ``msg_class`` given as the bytes it serialises to, as a channel forwards what it
        received; a runtime may deliver those bytes without re-serialising. A header's seq in
        ``data`` is the publisher's to set, as publish sets it."""
        raise NotImplementedError

    def subscribe(self, topic, msg_class, callback, queue_size=10, required=True):
        """``callback(msg)`` for every message on ``topic``. ``required``: a publisher of it is
        part of the scenario, so start-up waits until it is connected."""
        raise NotImplementedError

    def subscribe_raw(self, topic, msg_class, callback, queue_size=100, required=True):
        """For the channel: ``callback(msg, nbytes, data)`` with the message, its serialised
        size and bytes, or ``callback(None, error_text, None)`` for a message of another type or
        that does not deserialise (counted and dropped by the node)."""
        raise NotImplementedError

    def service(self, name, srv_class, handler):
        """Serve ``name``: ``handler(request) -> response``."""
        raise NotImplementedError

    def service_proxy(self, name, srv_class, timeout):
        """A callable ``proxy(*request_args) -> response``; raises ServiceUnavailable when no
        server answers within ``timeout`` (wall s in rospy, immediate in batch)."""
        raise NotImplementedError

    # -- time -----------------------------------------------------------------------------
    def now(self):
        """Sim time, float seconds."""
        raise NotImplementedError

    def timer(self, period, callback, oneshot=False):
        """``callback(now)`` every ``period`` sim seconds (once after ``period`` if oneshot);
        ``now`` is the sim time of the call."""
        raise NotImplementedError

    # -- logging and life cycle -----------------------------------------------------------
    def loginfo(self, fmt, *args):
        raise NotImplementedError

    def logwarn(self, fmt, *args):
        raise NotImplementedError

    def logerr(self, fmt, *args):
        raise NotImplementedError

    def logwarn_throttle(self, period, text, key=None):
        """At most one warning per ``period`` sim seconds per ``key`` (default: the calling
        line, so a changing count in ``text`` does not defeat the throttle)."""
        if key is None:
            import sys
            frame = sys._getframe(1)
            key = (frame.f_code.co_filename, frame.f_lineno)
        if not hasattr(self, '_throttle'):
            self._throttle = {}
        now = self.now()
        last = self._throttle.get(key)
        if last is None or now - last >= period or now < last:
            self._throttle[key] = now
            self.logwarn('%s', text)

    def on_shutdown(self, callback):
        """``callback()`` once when the node ends, whatever ends it."""
        raise NotImplementedError

    def shutdown(self, code=0, reason=''):
        """End this node with exit status ``code`` (the monitor's verdict ends the scenario)."""
        raise NotImplementedError


def config_keys(files, config_dir=None):
    """The top-level keys of config/<file> for each file name in ``files``."""
    if config_dir is None:
        from swarm_runtime.launch_args import package_dir
        config_dir = os.path.join(package_dir(), 'config')
    keys = set()
    for f in files:
        with open(os.path.join(config_dir, f)) as stream:
            keys.update((yaml.safe_load(stream) or {}).keys())
    return keys


def unread_params(present, read, shared=()):
    """The keys of a node's private namespace to warn about, sorted.

    ``present``: the top-level keys there; ``read``: those the node read while it was built;
    ``shared``: the keys of the config files it shares with other nodes (config/mission.yaml is
    loaded into every task-allocation node and each reads only its own keys). A key in neither
    is unknown to every node of the package: misspelt, or left over."""
    return sorted(k for k in present if k not in read and k not in set(shared))
