"""The live clock waits until rosbag record subscribes to every published topic."""
import pytest

ros_runtime = pytest.importorskip('swarm_runtime.ros_runtime')


def test_unrecorded_topics_lists_published_topics_the_recorder_lacks():
    state = [
        [('/clock', ['/clock']), ('/robot1/odom', ['/vehicle_simulator']),
         ('/BASE/taskstatus', ['/BASE/authority']), ('/record/only', ['/record'])],
        [('/clock', ['/robot1/trust', '/record']), ('/robot1/odom', ['/globalsync'])],
        [],
    ]
    assert ros_runtime.unrecorded_topics(state, '/record') == ['/BASE/taskstatus', '/robot1/odom']
    state[1] += [('/robot1/odom', ['/record']), ('/BASE/taskstatus', ['/record'])]
    assert ros_runtime.unrecorded_topics(state, '/record') == []
