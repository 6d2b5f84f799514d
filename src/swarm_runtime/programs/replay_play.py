"""rosbag play --clock of one bag, without the bag's own /clock (launch/replay.launch).

usage: replay_play BAG [rosbag play options ...]

A live bag (rosbag record -a) holds the run's /clock as well; played next to the player's own
--clock, the two would make sim time jump back and forth. So this plays every topic of the bag
but /clock and /view/markers (rosbag play has no exclude option, only --topics) and waits 2
wall s after advertising, so that the visualizer is connected before the first message.
"""
import os
import sys

import rosbag

# The player's --clock replaces the recorded clock; the replay's own visualizer redraws the
# markers a run with view:=true recorded (two publishers would interleave two pictures).
NOT_PLAYED = ('/clock', '/view/markers')


def topics_to_play(bag_path):
    with rosbag.Bag(bag_path) as bag:
        return sorted(t for t in bag.get_type_and_topic_info().topics if t not in NOT_PLAYED)


def main(argv=None):
    """Become `rosbag play --clock ... BAG --topics ...` (does not return then); 2 for a missing
    bag, 0 after --help."""
    argv = sys.argv[1:] if argv is None else list(argv)
    args = [a for a in argv if not a.startswith('__')]   # roslaunch's __name:=, __log:=
    if args[:1] in (['-h'], ['--help']):
        sys.stdout.write(__doc__)
        return 0
    if not args:
        sys.stderr.write('usage: replay_play BAG [rosbag play options ...]\n')
        return 2
    bag_path = args[0]
    if not os.path.isfile(bag_path):
        sys.stderr.write('replay_play: bag:=%s: no such file\n' % bag_path)
        return 2
    cmd = ['rosbag', 'play', '--clock', '-d', '2'] + args[1:] + [bag_path, '--topics'] + topics_to_play(bag_path)
    os.execvp(cmd[0], cmd)
