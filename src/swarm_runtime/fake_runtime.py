"""FakeContext: a runtime.NodeContext for unit tests, driven by hand (no ROS, no threads).

    ctx = FakeContext('mypagerank', 'robot1', {'~damping': 0.85, 'agent_name': 'robot1', ...})
    node = MyPagerank(ctx)
    ctx.deliver('in/TrustTable', msg)        # every subscriber of the topic gets it
    ctx.advance(2.0)                         # sim time moves on; due timers fire in time order
    ctx.published('MyPagerank')              # [msg, ...] published so far
    ctx.call_service('CostToSell', request)  # a service this node serves
    ctx.serve('CostToSell', handler)         # a server another node would provide

Parameter keys may be private (``'~x'``), relative (``'x'``) or global (``'/x'``); they are
resolved like topics. ``config(file, private=True)`` loads a config/*.yaml file the way the
launch does. Log lines are kept in ``logs`` as (level, text).
"""
import heapq
import io
import itertools
import os

import yaml

from swarm_runtime.contract import MISSING, NodeContext, ServiceUnavailable, resolve
from swarm_runtime.launch_args import package_dir

CONFIG_DIR = os.path.join(package_dir(), 'config')


def config(name):
    """The parameters of config/<name> as a dict."""
    with open(os.path.join(CONFIG_DIR, name)) as f:
        return yaml.safe_load(f) or {}


class FakePublisher(object):
    def __init__(self, ctx, topic, latch, msg_class=None):
        self.ctx, self.topic, self.latch, self.msg_class = ctx, topic, latch, msg_class

    def publish_serialized(self, data):
        """Noted (and looped back) as the message of ``data``, as publish(msg) would be."""
        self.publish(self.msg_class().deserialize(data))

    def publish(self, msg):
        self.ctx.publications.append((self.ctx.time, self.topic, msg))
        if self.ctx.loopback:
            self.ctx.deliver(self.topic, msg)


class FakeContext(NodeContext):
    def __init__(self, name, namespace='', params=None, time=0.0, loopback=False):
        """``loopback``: a message this node publishes reaches its own subscribers of that
        topic (as mypagerank hears its trusttimespagerank's out/TrustTable through ROS)."""
        self.name, self.namespace = name, namespace
        self.params = {}
        for key, value in (params or {}).items():
            self.params[self.resolve(key)] = value
        self.time = float(time)
        self.loopback = loopback
        self.read_private = set()
        self.publications = []        # (time, topic, msg)
        self.subscriptions = {}       # topic -> [(msg_class, callback, raw, required)]
        self.services = {}            # name -> handler
        self.timers = []              # heap of (due, seq, period, callback, oneshot)
        self._seq = itertools.count()
        self.logs = []
        self.shutdown_hooks = []
        self.exit_code = None
        self.shutdown_reason = None

    # -- parameters -----------------------------------------------------------------------
    def _lookup(self, resolved_name):
        if resolved_name in self.params:
            return self.params[resolved_name]
        # A namespace lookup returns the subtree, as rospy does.
        prefix = resolved_name.rstrip('/') + '/'
        sub = {k[len(prefix):]: v for k, v in self.params.items() if k.startswith(prefix)}
        return sub if sub else MISSING

    def set_params(self, params, private=True):
        """Add parameters: ``private`` puts plain keys under ``~`` (a config file loaded inside
        the node's <node> tag)."""
        for key, value in params.items():
            name = key if key[0] in '~/' or not private else '~' + key
            self.params[self.resolve(name)] = value

    def private_keys(self):
        prefix = self.resolve('~') + ('' if self.resolve('~').endswith('/') else '/')
        return sorted({k[len(prefix):].split('/')[0] for k in self.params if k.startswith(prefix)})

    # -- topics and services --------------------------------------------------------------
    def publisher(self, topic, msg_class, latch=False, queue_size=10):
        return FakePublisher(self, self.resolve(topic), latch, msg_class)

    def subscribe(self, topic, msg_class, callback, queue_size=10, required=True):
        self.subscriptions.setdefault(self.resolve(topic), []).append((msg_class, callback, False, required))

    def subscribe_raw(self, topic, msg_class, callback, queue_size=100, required=True):
        self.subscriptions.setdefault(self.resolve(topic), []).append((msg_class, callback, True, required))

    def deliver(self, topic, msg):
        """Hand ``msg`` to every subscriber of ``topic`` (raw subscribers get its size and bytes)."""
        for msg_class, callback, raw, _ in list(self.subscriptions.get(self.resolve(topic), [])):
            if raw:
                buf = io.BytesIO()
                msg.serialize(buf)
                if msg._type != msg_class._type:
                    callback(None, 'type %s, expected %s' % (msg._type, msg_class._type), None)
                else:
                    callback(msg, len(buf.getvalue()), buf.getvalue())
            else:
                callback(msg)

    def deliver_bytes(self, topic, data, type_name):
        """A raw subscriber of ``topic`` gets serialised ``data`` said to be of ``type_name``."""
        for msg_class, callback, raw, _ in self.subscriptions.get(self.resolve(topic), []):
            if not raw:
                continue
            try:
                if type_name != msg_class._type:
                    raise ValueError('type %s, expected %s' % (type_name, msg_class._type))
                msg = msg_class().deserialize(data)
            except Exception as err:
                callback(None, str(err), None)
                continue
            callback(msg, len(data), bytes(data))

    def published(self, topic):
        topic = self.resolve(topic)
        return [m for _, t, m in self.publications if t == topic]

    def service(self, name, srv_class, handler):
        self.services[self.resolve(name)] = handler

    def serve(self, name, handler):
        self.services[self.resolve(name)] = handler

    def call_service(self, name, request):
        return self.services[self.resolve(name)](request)

    def service_proxy(self, name, srv_class, timeout):
        resolved = self.resolve(name)

        def call(*args):
            handler = self.services.get(resolved)
            if handler is None:
                raise ServiceUnavailable('no server for %s' % resolved)
            return handler(srv_class._request_class(*args))
        return call

    # -- time -----------------------------------------------------------------------------
    def now(self):
        return self.time

    def timer(self, period, callback, oneshot=False):
        heapq.heappush(self.timers, (self.time + period, next(self._seq), period, callback, oneshot))

    def advance(self, seconds):
        """Move sim time on by ``seconds``, firing every timer due on the way, in time order."""
        end = self.time + seconds
        while self.timers and self.timers[0][0] <= end + 1e-9 and self.exit_code is None:
            due, _, period, callback, oneshot = heapq.heappop(self.timers)
            self.time = max(self.time, due)
            if not oneshot:
                heapq.heappush(self.timers, (due + period, next(self._seq), period, callback, oneshot))
            callback(self.time)
        if self.exit_code is None:
            self.time = end

    def set_time(self, t):
        """Jump to sim time ``t`` without firing timers (for a node without timers)."""
        self.time = float(t)

    # -- logging and life cycle -----------------------------------------------------------
    def loginfo(self, fmt, *args):
        self.logs.append(('info', fmt % args if args else fmt))

    def logwarn(self, fmt, *args):
        self.logs.append(('warn', fmt % args if args else fmt))

    def logerr(self, fmt, *args):
        self.logs.append(('err', fmt % args if args else fmt))

    def on_shutdown(self, callback):
        self.shutdown_hooks.append(callback)

    def shutdown(self, code=0, reason=''):
        if self.exit_code is not None:
            return
        self.exit_code, self.shutdown_reason = code, reason
        for hook in self.shutdown_hooks:
            hook()

    def end(self):
        """The run ends from outside (e.g. the clock's duration): the shutdown hooks run."""
        self.shutdown(0, 'ended from outside')


__all__ = ['FakeContext', 'config', 'resolve']
