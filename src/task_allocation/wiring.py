"""Subscriptions that are known to be connected before sim time starts (the one ROS helper of
task_allocation; everything else in the package is ROS-free).

Why. With some 45 rospy processes starting at once on two cores, a subscriber now and then never
gets connected to a publisher that does exist: rospy does not retry when the master's update or
the TCP handshake fails at start-up. In a measured Test 2 rostest robot3's bidding was never
connected to its own authority's ``taskstatus``; it bid all mission long but never learned it
had won anything, so robot3 completed nothing and the mission stayed unverified. Nothing in the
log said so.

What. ``Wiring.subscribe`` is ``rospy.Subscriber`` plus a note of the arguments. ``wait`` blocks
until every subscription marked ``required`` (its publisher is part of the scenario, so it must
connect) has at least one connection; a subscription still unconnected after ``retry`` seconds
is dropped and made again, which registers it with the master afresh. Nodes call ``wait`` at the
end of their constructor, after creating their own publishers (so no two nodes wait for each
other), and before ``nodeutil.run_node`` reports them ready, so the clock starts sim time only
once the task-allocation wiring is complete.

Wall time. ``wait`` runs before sim time starts (the clock waits for every node), so it sleeps
on wall time, as the clock's own start-up wait does; ``rospy.sleep`` would wait for a /clock that
is not ticking yet. After ``timeout`` seconds it logs the topics still unconnected and returns
them, so a broken scenario is loud rather than silent.
"""
import time

import rospy


class Wiring(object):
    def __init__(self):
        self._subs = []            # [spec, subscriber]; spec = (topic, type, callback, args, queue_size, required)

    def subscribe(self, topic, msg_type, callback, callback_args=None, queue_size=None, required=True):
        spec = (topic, msg_type, callback, callback_args, queue_size, required)
        entry = [spec, self._make(spec)]
        self._subs.append(entry)
        return entry[1]

    @staticmethod
    def _make(spec):
        topic, msg_type, callback, callback_args, queue_size, _ = spec
        return rospy.Subscriber(topic, msg_type, callback, callback_args, queue_size=queue_size)

    def unconnected(self):
        """Resolved names of the required subscriptions without a connection."""
        return [e[1].resolved_name for e in self._subs if e[0][5] and e[1].get_num_connections() == 0]

    def wait(self, timeout=120.0, retry=5.0, poll=0.1):
        """Block (wall time) until every required subscription is connected; see the module
        docstring. Returns the names still unconnected at `timeout` (empty when all are)."""
        start = time.monotonic()
        since = {id(e): start for e in self._subs}
        while not rospy.is_shutdown():
            now = time.monotonic()
            missing = [e for e in self._subs if e[0][5] and e[1].get_num_connections() == 0]
            if not missing:
                return []
            if now - start > timeout:
                names = [e[1].resolved_name for e in missing]
                rospy.logerr('%s: still not connected after %.0f s: %s', rospy.get_name(), timeout, names)
                return names
            for entry in missing:
                if now - since[id(entry)] > retry:
                    rospy.logwarn('%s: %s has no publisher connected yet; subscribing again',
                                  rospy.get_name(), entry[1].resolved_name)
                    entry[1].unregister()
                    entry[1] = self._make(entry[0])
                    since[id(entry)] = now
            time.sleep(poll)
        return self.unconnected()
