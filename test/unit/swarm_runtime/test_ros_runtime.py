"""swarm_runtime.ros_runtime.Wiring with a stand-in for rospy: a subscription that never connects is made
again until it does; one that is not required is not waited for."""
import pytest
import rospy

from swarm_runtime import ros_runtime as wiring


class FakeSubscriber:
    made = []
    connect_after = {}          # topic -> how many subscriptions of it fail before one connects

    def __init__(self, topic, msg_type, callback, callback_args=None, queue_size=None):
        self.resolved_name = '/robot1/' + topic
        self.unregistered = False
        FakeSubscriber.made.append(topic)
        self.connected = FakeSubscriber.made.count(topic) > FakeSubscriber.connect_after.get(topic, 0)

    def get_num_connections(self):
        return 1 if self.connected else 0

    def unregister(self):
        self.unregistered = True


class FakeRospy:
    Subscriber = FakeSubscriber
    AnyMsg = rospy.AnyMsg
    logged = []

    @staticmethod
    def is_shutdown():
        return False

    @staticmethod
    def get_name():
        return '/robot1/bidding'

    @classmethod
    def logwarn(cls, *args):
        cls.logged.append(('warn', args[0] % args[1:]))

    @classmethod
    def logerr(cls, *args):
        cls.logged.append(('err', args[0] % args[1:]))


@pytest.fixture(autouse=True)
def fake_rospy(monkeypatch):
    FakeSubscriber.made, FakeSubscriber.connect_after, FakeRospy.logged = [], {}, []
    monkeypatch.setattr(wiring, 'rospy', FakeRospy)


def test_unconnected_subscription_is_made_again_until_it_connects():
    FakeSubscriber.connect_after = {'taskstatus': 2}
    w = wiring.Wiring()
    first = w.subscribe('taskstatus', object, print, queue_size=10)
    w.subscribe('odom', object, print)
    w.subscribe('task', object, print, required=False)
    FakeSubscriber.connect_after['task'] = 99
    assert w.wait(timeout=5.0, retry=0.01, poll=0.001) == []
    assert FakeSubscriber.made.count('taskstatus') == 3 and first.unregistered
    assert FakeSubscriber.made.count('task') == 1          # not required: never waited for
    assert [kind for kind, _ in FakeRospy.logged] == ['warn', 'warn']


def test_gives_up_loudly_after_the_timeout():
    FakeSubscriber.connect_after = {'pageranks': 10 ** 6}
    w = wiring.Wiring()
    w.subscribe('pageranks', object, print)
    assert w.wait(timeout=0.05, retry=1.0, poll=0.001) == ['/robot1/pageranks']
    assert FakeRospy.logged[-1][0] == 'err' and 'pageranks' in FakeRospy.logged[-1][1]


class FakeAnyMsg:
    def __init__(self, type_name, buff):
        self._connection_header = {'type': type_name}
        self._buff = buff


def test_raw_subscription_checks_the_type_and_reports_the_size():
    import io
    from adaptive_autonomy.msg import StateRelay
    got = []
    raw = wiring._Raw(StateRelay, lambda msg, n, _data: got.append((msg, n)))
    msg = StateRelay(sender='robot1', id='robot1', battery=90, task=3)
    buf = io.BytesIO()
    msg.serialize(buf)
    raw(FakeAnyMsg('adaptive_autonomy/StateRelay', buf.getvalue()))
    assert got[-1][0] == msg and got[-1][1] == len(buf.getvalue())
    raw(FakeAnyMsg('std_msgs/String', buf.getvalue()))                 # another type
    assert got[-1][0] is None and 'std_msgs/String' in got[-1][1]
    raw(FakeAnyMsg('adaptive_autonomy/StateRelay', b'\x05\x00'))         # cut short
    assert got[-1][0] is None


def test_raw_subscription_hands_the_bytes_and_a_forwarding_publisher():
    import io
    from adaptive_autonomy.msg import StateRelay
    got, sent = [], []
    raw = wiring._Raw(StateRelay, lambda *args: got.append(args))
    msg = StateRelay(sender='robot1', id='robot1', battery=90, task=3)
    buf = io.BytesIO()
    msg.serialize(buf)
    raw(FakeAnyMsg('adaptive_autonomy/StateRelay', buf.getvalue()))
    assert got[-1] == (msg, len(buf.getvalue()), buf.getvalue())
    raw(FakeAnyMsg('std_msgs/String', buf.getvalue()))
    assert got[-1][0] is None and got[-1][2] is None

    class RospyPublisher(object):
        data_class = StateRelay

        def publish(self, m):
            sent.append(m)
    wiring._Publisher(RospyPublisher()).publish_serialized(buf.getvalue())
    assert len(sent) == 1 and isinstance(sent[0], rospy.AnyMsg)
    out = io.BytesIO()
    rospy.msg.serialize_message(out, 7, sent[0])   # what rospy's publisher does with it
    assert out.getvalue()[4:] == buf.getvalue()      # after rospy's length prefix


def test_bytes_of_a_header_message_get_rospys_seq():
    import io
    from geometry_msgs.msg import PointStamped
    msg = PointStamped()
    msg.header.frame_id = 'odom'
    msg.point.x = 2.5
    buf = io.BytesIO()
    msg.serialize(buf)       # seq 0
    sent = []

    class RospyPublisher(object):
        data_class = PointStamped

        def publish(self, m):
            sent.append(m)
    wiring._Publisher(RospyPublisher()).publish_serialized(buf.getvalue())
    out = io.BytesIO()
    rospy.msg.serialize_message(out, 7, sent[0])
    msg.header.seq = 7
    expected = io.BytesIO()
    rospy.msg.serialize_message(expected, 7, msg)
    assert out.getvalue() == expected.getvalue()
    assert PointStamped().deserialize(out.getvalue()[4:]).header.seq == 7
