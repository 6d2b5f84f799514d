"""/channel/stats in a large swarm (issue 10): fewer, smaller messages, the same last values.

Up to ~stats_all_links_up_to agents every message carries every link/topic entry once a
stats_period (the thesis's 3-4 AUVs); above it a message comes every stats_period * agents /
stats_all_links_up_to and carries only the entries whose counters changed, so a reader that
keeps the last entry per (src, dst, topic), as analysis/bagreader does, ends with the same
totals as from the full messages.
"""
import pytest
from geometry_msgs.msg import Point

from adaptive_autonomy.msg import StateRelay
from swarm_runtime.convert import stamp
from swarm_runtime.params import ParamError
from unit.nodectx import make


def relay(agent, t):
    return StateRelay(sender=agent, id=agent, stamp=stamp(t), battery=90, pos=Point(), destination=Point(), task=-1)


def run(robots, limit, seconds=12.0):
    """A globalsync where robot1 talks every second and robot2 only once, at 0.5 s."""
    ctx, node = make('globalsync', robots=robots, private={'stats_all_links_up_to': limit, 'tick': 0.05})
    ctx.advance(0.5)   # (FakeContext.advance takes a duration)
    ctx.deliver('/robot2/out/state', relay('robot2', 0.5))
    for k in range(int(seconds)):
        ctx.advance(1.0)
        ctx.deliver('/robot1/out/state', relay('robot1', 1.5 + k))
    ctx.advance(10.0)
    return ctx, node, [(ts, msg) for ts, topic, msg in ctx.publications if topic == '/channel/stats']


def last_per_link(messages):
    last = {}
    for _, msg in messages:
        for ln in msg.links:
            last[(ln.src, ln.dst, ln.topic)] = (ln.offered_msgs, ln.delivered_msgs, ln.dropped_msgs,
                                                ln.queue_length, ln.mean_latency, ln.max_latency)
    return last


def test_a_small_swarm_keeps_every_link_in_every_message_once_a_second():
    _, node, msgs = run(robots=3, limit=11)
    assert node.stats_sent is None
    times = [t for t, _ in msgs]
    assert times[:3] == pytest.approx([1.0, 2.0, 3.0])
    # From the message after robot2's only send on, robot2's links are in every message.
    for _, msg in msgs[1:]:
        assert {ln.dst for ln in msg.links if ln.src == 'robot2'} == {'BASE', 'robot1', 'robot3'}


def test_a_large_swarm_gets_changed_entries_only_less_often_and_the_same_totals():
    _, full_node, full = run(robots=3, limit=11)
    ctx, node, large = run(robots=3, limit=2)     # 4 agents > 2: the large-swarm form
    assert node.stats_sent is not None
    period = 1.0 * 4 / 2
    assert [t for t, _ in large][:3] == pytest.approx([period, 2 * period, 3 * period])
    # robot2 spoke once: its entries appear in one message only; robot1's in every one.
    with_robot2 = [t for t, msg in large if any(ln.src == 'robot2' for ln in msg.links)]
    assert len(with_robot2) == 1
    assert all(any(ln.src == 'robot1' for ln in msg.links) for _, msg in large[:5])
    # The last entry per link/topic is the same as the small-swarm form's at the end.
    assert last_per_link(large) == last_per_link(full)
    assert sum(len(msg.links) for _, msg in large) < sum(len(msg.links) for _, msg in full) / 3


def test_stats_all_links_up_to_is_checked():
    with pytest.raises(ParamError, match=r'^parameter ~stats_all_links_up_to: invalid value 0 \(must be >= 1\)'):
        make('globalsync', robots=2, private={'stats_all_links_up_to': 0})


def test_the_faithful_channel_queues_and_forwards_the_senders_bytes():
    from swarm_main.channel.codec import ros_bytes
    ctx, node = make('globalsync', robots=3, private={'tick': 0.05, 'min_dist': 7.0, 'max_dist': 20.0,
                                                      'max_bps': 1000.0})   # Test 2's channel
    assert node.forward_bytes                     # ros codec, no auth, no adversary, no bounds
    from nav_msgs.msg import Odometry
    for k, robot in enumerate(('robot1', 'robot2', 'robot3')):   # 10-12 m apart: the band, queues fill
        odom = Odometry()
        odom.pose.pose.position.x = 10.0 + k
        ctx.deliver('/%s/odom' % robot, odom)
    sent = relay('robot1', 0.5)
    ctx.advance(0.5)
    for _ in range(3):
        ctx.deliver('/robot1/out/state', sent)
    queued = [e for link in node.channel.links.values() for e in link.queue.items]
    assert queued and all(isinstance(e[2], bytes) for e in queued)
    ctx.advance(30.0)
    got = [msg for _t, topic, msg in ctx.publications if topic.endswith('/in/state')]
    assert got and all(ros_bytes(m) == ros_bytes(sent) for m in got)


def test_an_authenticated_channel_checks_each_frame_instead():
    ctx, node = make('globalsync', robots=3, private={'tick': 0.05, 'auth': True, 'codec': 'compact'})
    assert not node.forward_bytes


def genpy_channel_stats(channel, distance, now, malformed):
    """The reference: /channel/stats built from LinkStats messages and serialised by genpy."""
    import io
    from adaptive_autonomy.msg import ChannelStats, LinkStats
    out = ChannelStats(stamp=stamp(now), malformed=malformed)
    for (src, dst, topic), s in sorted(channel.stats.items()):
        dist = distance(src, dst)
        out.links.append(LinkStats(
            src=src, dst=dst, topic=topic, offered_msgs=s.offered_msgs, offered_bytes=s.offered_bytes,
            delivered_msgs=s.delivered_msgs, delivered_bytes=s.delivered_bytes, dropped_msgs=s.dropped_msgs,
            dropped_bytes=s.dropped_bytes, dropped_loss=s.dropped_loss, dropped_range=s.dropped_range,
            dropped_queue=s.dropped_queue, dropped_fault=s.dropped_fault, dropped_bad_tag=s.dropped_bad_tag,
            dropped_unknown_sender=s.dropped_unknown_sender, dropped_replay=s.dropped_replay,
            dropped_sender_mismatch=s.dropped_sender_mismatch, dropped_undecodable=s.dropped_undecodable,
            queue_length=s.queued, mean_latency=s.mean_latency, max_latency=s.latency_max, distance=dist,
            bps=channel.model.bps(dist)))
    buff = io.BytesIO()
    out.serialize(buff)
    return buff.getvalue()


def test_the_stats_bytes_are_what_genpy_makes_of_the_same_entries():
    from adaptive_autonomy.msg import ChannelStats
    from swarm_main.nodes.globalsync import channel_stats_bytes
    from nav_msgs.msg import Odometry
    ctx, node, msgs = run(robots=3, limit=11)    # no positions yet: every link out of range
    for k, robot in enumerate(('robot1', 'robot2', 'robot3')):
        odom = Odometry()
        odom.pose.pose.position.x = 3.0 * k
        ctx.deliver('/%s/odom' % robot, odom)
    for k in range(5):
        ctx.deliver('/robot1/out/state', relay('robot1', 30.0 + k))
        ctx.advance(1.0)
    links = ChannelStats().deserialize(channel_stats_bytes(node.channel, node.distance, 21.25, 3)).links
    assert any(ln.delivered_msgs for ln in links) and any(ln.dropped_range for ln in links)
    assert 3.0 in {ln.distance for ln in links}
    node.malformed = 3
    data = channel_stats_bytes(node.channel, node.distance, 21.25, 3)
    assert data == genpy_channel_stats(node.channel, node.distance, 21.25, 3)
