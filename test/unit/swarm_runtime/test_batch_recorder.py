"""swarm_runtime.batch.recorder: the bag BagWriter writes is rosbag.Bag's, byte for byte (the
same raw messages, times and connection headers, several chunks), and the in-memory records
are what the bag holds, in publish order."""
import rosbag
import genpy
from std_msgs.msg import Float32, String

from swarm_runtime.batch.recorder import Recorder, record_time


def publishes():
    """(topic, class, bytes, sim time, caller id, latch): three topics, times that repeat."""
    out = []
    for k in range(400):
        now = 0.05 * (k // 3)
        if k % 3 == 0:
            msg, topic, cls = String(data='line %d ' % k * (k % 7)), '/a/text', String
        elif k % 3 == 1:
            msg, topic, cls = Float32(data=k / 7.0), '/b/value', Float32
        else:
            msg, topic, cls = String(data='latched'), '/scenario', String
        buff = __import__('io').BytesIO()
        msg.serialize(buff)
        out.append((topic, cls, buff.getvalue(), now, '/node%d' % (k % 3), topic == '/scenario'))
    return out


def rosbag_write(path, records, threshold):
    bag = rosbag.Bag(path, 'w', chunk_threshold=threshold)
    headers = {}
    for topic, cls, data, now, callerid, latch in records:
        header = headers.setdefault(topic, {
            'topic': topic, 'type': cls._type, 'md5sum': cls._md5sum, 'message_definition': cls._full_text,
            'callerid': callerid, 'latching': '1' if latch else '0'})
        t = genpy.Time.from_sec(now) if now > 0.0 else genpy.Time(0, 1)
        bag.write(topic, (cls._type, data, cls._md5sum, cls), t, raw=True, connection_header=header)
    bag.close()


def test_the_bag_is_rosbags_byte_for_byte(tmp_path, monkeypatch):
    from swarm_runtime.batch import recorder
    monkeypatch.setattr(recorder, 'CHUNK_THRESHOLD', 2000)   # several chunks
    records = publishes()
    ours, theirs = str(tmp_path / 'ours.bag'), str(tmp_path / 'theirs.bag')
    rec = Recorder(ours, keep=True)
    for r in records:
        rec.write(*r)
    rec.close()
    rosbag_write(theirs, records, 2000)
    with open(ours, 'rb') as a, open(theirs, 'rb') as b:
        assert a.read() == b.read()
    with rosbag.Bag(ours) as bag:
        assert len(bag._chunks) > 3
        assert bag.get_message_count() == len(records)
    assert [(r[0], r[4], r[5]) for r in rec.records] == [(r[0], r[1], r[2]) for r in records]
    assert [r[2:4] for r in rec.records] == [record_time(r[3]) for r in records]


def test_records_without_a_bag():
    rec = Recorder(None, keep=True)
    for r in publishes()[:5]:
        rec.write(*r)
    rec.close()
    assert rec.bag is None and rec.count == 5
    assert [r[1] for r in rec.records] == [0, 1, 2, 0, 1]   # connection ids, by first publish
    assert record_time(0.0) == (0, 1)   # time 0 is no valid record time
    t = genpy.Time.from_sec(574.45)
    assert record_time(574.45) == (t.secs, t.nsecs)


def test_records_keep_the_bytes_of_the_topics_asked_for_only():
    rec = Recorder(None, keep=lambda topic: topic != '/b/value')
    records = publishes()[:6]
    for r in records:
        rec.write(*r)
    assert [(r[0], r[5]) for r in rec.records] == [(r[0], None if r[0] == '/b/value' else r[2]) for r in records]
    assert [r[2:4] for r in rec.records] == [record_time(r[3]) for r in records]
