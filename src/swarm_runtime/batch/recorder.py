"""The batch run's bag: every publish, at its sim time, with rosbag's Python API.

A live run's bag comes from ``rosbag record -a``; this one has the same topics and types
(``/rosout`` and ``/rosout_agg`` included; not ``/clock``: there are no clock ticks). Record
time = the sim time of the publish. Each message is written from the bytes it was sent as, so
the bag holds exactly what the subscribers got. Nothing of the wall clock goes in, so the same
run writes the same bag.
"""
import rosbag
import genpy


class Recorder(object):
    def __init__(self, path):
        self.path = path
        self.bag = rosbag.Bag(path, 'w')
        self.headers = {}
        self.count = 0

    def write(self, topic, cls, data, now, callerid, latch):
        header = self.headers.get(topic)
        if header is None:
            # rosbag keeps one connection per topic; the first publisher names it
            header = self.headers[topic] = {
                'topic': topic, 'type': cls._type, 'md5sum': cls._md5sum,
                'message_definition': cls._full_text, 'callerid': callerid,
                'latching': '1' if latch else '0'}
        # Time 0 is no valid record time for rosbag play (C++: below ros::TIME_MIN, "contains
        # invalid time"), which would skip the latched /scenario and mission tree of sim 0.
        t = genpy.Time.from_sec(now) if now > 0.0 else genpy.Time(0, 1)
        self.bag.write(topic, (cls._type, data, cls._md5sum, cls), t, raw=True, connection_header=header)
        self.count += 1

    def close(self):
        if self.bag is not None:
            self.bag.close()
            self.bag = None
