"""The channel's queue disciplines (swarm_main.channel.model): what a full link queue drops."""
import pytest

from swarm_main.channel.model import Channel, LinkModel
from swarm_runtime.params import ParamError

# 1000 bit/s at 10 m: a 125 B message occupies the link for 1 s; no loss.
MODEL = LinkModel(min_dist=0.0, max_dist=1000.0, max_bps=1000.0 * 100 / 99, max_loss=0.0)


def channel(discipline, max_queue):
    return Channel(['A', 'B'], MODEL, lambda a, b: 10.0, max_queue=max_queue, queue_discipline=discipline)


def run(ch, offers):
    """Offer (topic, payload) from A to B at t = 0, then drain; the payloads as B receives them."""
    for topic, payload in offers:
        ch.send('A', topic, payload, 125, 0.0, dst='B')
    got, t = [], 0.0
    while ch.next_event() is not None:
        t = ch.next_event()
        got.extend(d.payload for d in ch.advance(t))
    return got


FLOOD = [('state', i) for i in range(5)]


def test_drop_newest_keeps_the_first_messages():
    ch = channel('drop_newest', 2)
    assert run(ch, FLOOD) == [0, 1, 2]   # 0 on the air, 1 and 2 queued, 3 and 4 dropped
    s = ch.stats[('A', 'B', 'state')]
    assert (s.dropped_queue, s.delivered_msgs, s.queued) == (2, 3, 0)


def test_drop_oldest_keeps_the_newest_messages():
    ch = channel('drop_oldest', 2)
    assert run(ch, FLOOD) == [0, 3, 4]   # 1 and 2 made room for 3 and 4
    s = ch.stats[('A', 'B', 'state')]
    assert (s.dropped_queue, s.delivered_msgs, s.queued) == (2, 3, 0)


@pytest.mark.parametrize('discipline', ['drop_newest', 'drop_oldest'])
def test_max_queue_0_is_an_unbounded_fifo(discipline):
    assert run(channel(discipline, 0), FLOOD) == [0, 1, 2, 3, 4]


def test_per_topic_gives_a_quiet_topic_room_and_turns():
    offers = FLOOD + [('TrustTable', 't0')]
    # One FIFO: the trust table finds the queue full of states.
    assert run(channel('drop_newest', 2), offers) == [0, 1, 2]
    # A queue per topic: the trust table has its own room and is served before the next state.
    ch = channel('per_topic', 2)
    assert run(ch, offers) == [0, 1, 't0', 2]
    assert ch.stats[('A', 'B', 'state')].dropped_queue == 2
    assert ch.stats[('A', 'B', 'TrustTable')].dropped_queue == 0
    assert all(s.queued == 0 for s in ch.stats.values())


def test_per_topic_round_robin_alternates_busy_topics():
    offers = [('state', 's0'), ('state', 's1'), ('state', 's2'), ('bid', 'b0'), ('bid', 'b1')]
    assert run(channel('per_topic', 0), offers) == ['s0', 's1', 'b0', 's2', 'b1']


def test_an_unknown_discipline_is_refused_by_name():
    with pytest.raises(ParamError, match=r"parameter queue_discipline: invalid value 'lifo'"):
        channel('lifo', 2)
