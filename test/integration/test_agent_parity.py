"""layout:=agent (a process per agent) against the batch runner, as test_batch_parity does for the node
layout: the small mission on Test 1, live with one process per agent (speed 5, niced) and in
batch. Both are verified with the same tasks, each agent's PageRank agrees within
test_batch_parity's tolerance, and the live bag has the batch bag's topics with the same types
(plus /clock), so analysis reads both alike. About a minute of wall time."""
import os

import rosbag

from integration.test_batch_parity import REPO, assert_pageranks_agree, completed, run


def topics(bag):
    with rosbag.Bag(bag) as b:
        return {t: v.msg_type for t, v in b.get_type_and_topic_info().topics.items()}


def test_agent_layout_and_batch_agree_on_the_small_mission(tmp_path):
    live_bag, batch_bag = str(tmp_path / 'live.bag'), str(tmp_path / 'batch.bag')
    live = run([os.path.join(REPO, 'scripts', 'run_scenario'), 'speed:=5', 'layout:=agent'], live_bag, 300)
    batch = run(['/usr/bin/python3', os.path.join(REPO, 'nodes', 'batch')], batch_bag, 300)
    assert 'layout agent' in live
    assert 'MISSION VERIFIED: 4 tasks' in live and 'MISSION VERIFIED: 4 tasks' in batch
    assert completed(live_bag, str(tmp_path / 'live')) == completed(batch_bag, str(tmp_path / 'batch')) \
        == [10, 11, 20, 21]
    live_topics, batch_topics = topics(live_bag), topics(batch_bag)
    assert live_topics.pop('/clock') == 'rosgraph_msgs/Clock'
    assert live_topics == batch_topics
    assert_pageranks_agree(live_bag, batch_bag)
