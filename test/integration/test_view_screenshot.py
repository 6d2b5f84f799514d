"""RViz under Xvfb (Mesa software rendering) draws the view: a screenshot of config/
adaptive_autonomy.rviz showing the markers of a hand-built state is not empty (the live view).

Skipped, saying why, where no display can be made (no Xvfb or rviz installed, or Xvfb does not
start). The picture is Xvfb's own framebuffer (``-fbdir``: an XWD file), so no screenshot tool
is needed. ``VIEW_SCREENSHOT=path.png`` keeps the picture (the README's was made so).
"""
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
WIDTH, HEIGHT = 1100, 800
TOOLBAR, STATUS_BAR = 70, 40     # px of RViz's window above and below the 3D view
MIN_PIXELS = 50                  # per marker colour: a task 1.2 m wide at 10 px/m is ~110 px

# Publishes the markers of hand_built() (the unit test's state, test/unit/swarm_main/test_view.py)
# twice a second; test/ is on its PYTHONPATH.
PUBLISHER = r'''
import time
import rospy
from unit.swarm_main.test_view import hand_built
from swarm_main.nodes.visualizer import TOPIC, marker_array
from swarm_main.view import markers
from visualization_msgs.msg import MarkerArray
rospy.init_node('view_screenshot_markers')
pub = rospy.Publisher(TOPIC, MarkerArray, queue_size=1, latch=True)
plain = markers(hand_built())
while not rospy.is_shutdown():
    pub.publish(marker_array(plain, 0.0))
    time.sleep(0.5)
'''


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def free_display():
    for n in range(90, 200):
        if not os.path.exists('/tmp/.X11-unix/X%d' % n) and not os.path.exists('/tmp/.X%d-lock' % n):
            return n
    return None


def read_xwd(path):
    """(width, height, rows of (r, g, b)) of an XWD file (Xvfb's framebuffer, 24/32 bit TrueColor)."""
    with open(path, 'rb') as f:
        data = f.read()
    fields = struct.unpack('>25I', data[:100])
    header_size, width, height = fields[0], fields[4], fields[5]
    byte_order, bits_per_pixel, bytes_per_line = fields[7], fields[11], fields[12]
    red_mask, green_mask, blue_mask = fields[14], fields[15], fields[16]
    ncolors = fields[19]
    if bits_per_pixel != 32:
        raise ValueError('XWD with %d bits per pixel' % bits_per_pixel)
    start = header_size + 12 * ncolors
    fmt = '<' if byte_order == 0 else '>'

    def channel(v, mask):
        shift = (mask & -mask).bit_length() - 1
        return (v & mask) >> shift
    rows = []
    for y in range(height):
        line = data[start + y * bytes_per_line: start + y * bytes_per_line + 4 * width]
        values = struct.unpack(fmt + '%dI' % width, line)
        rows.append([(channel(v, red_mask), channel(v, green_mask), channel(v, blue_mask)) for v in values])
    return width, height, rows


def count_colours(rows, colours, tolerance=40):
    """{name: pixels within ``tolerance`` per channel of colour (r, g, b in 0..1)}."""
    import numpy
    pixels = numpy.asarray(rows, dtype=numpy.int16)
    return {name: int((numpy.abs(pixels - numpy.array([int(255 * c) for c in rgb[:3]])) <= tolerance)
                      .all(axis=-1).sum())
            for name, rgb in colours.items()}


def save_png(rows, path, scale=1):
    import numpy
    from matplotlib import image
    arr = numpy.array(rows, dtype=numpy.uint8)[::scale, ::scale]
    image.imsave(path, arr)


class Procs(object):
    def __init__(self):
        self.procs = []

    def start(self, cmd, env, log):
        p = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(p)
        return p

    def stop(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, 15)
        for p in reversed(self.procs):
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, 9)
                p.wait()


def wait_for(condition, timeout, what, procs=()):
    """Poll ``condition`` (wall time) until true; fail naming ``what`` after ``timeout`` s or if a
    process of ``procs`` died."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return
        for name, p in procs:
            if p.poll() is not None:
                pytest.fail('%s exited with %s while waiting for %s'
                            % (name, p.returncode, what() if callable(what) else what))
        time.sleep(0.5)
    pytest.fail('timed out after %.0f s waiting for %s' % (timeout, what() if callable(what) else what))


def test_rviz_draws_the_markers_under_xvfb(tmp_path):
    from swarm_main import view
    if shutil.which('Xvfb') is None:
        pytest.skip('no display can be made: Xvfb is not installed (Debian package xvfb)')
    if shutil.which('rviz') is None:
        pytest.skip('no RViz: the Debian package rviz is not installed')
    display = free_display()
    if display is None:
        pytest.skip('no display can be made: no free X display number in :90..:199')
    fbdir = tempfile.mkdtemp(dir=str(tmp_path))
    port = free_port()
    env = dict(os.environ, DISPLAY=':%d' % display, ROS_MASTER_URI='http://localhost:%d' % port,
               LIBGL_ALWAYS_SOFTWARE='1', QT_X11_NO_MITSHM='1', PATH='/usr/bin:' + os.environ.get('PATH', ''))
    env.pop('ROS_IP', None)
    env['ROS_HOSTNAME'] = 'localhost'
    log = open(str(tmp_path / 'view.log'), 'w')
    procs = Procs()
    try:
        xvfb = procs.start(['Xvfb', ':%d' % display, '-screen', '0', '%dx%dx24' % (WIDTH, HEIGHT),
                            '-fbdir', fbdir, '-nolisten', 'tcp'], env, log)
        fb = os.path.join(fbdir, 'Xvfb_screen0')
        deadline = time.monotonic() + 30
        while not (os.path.exists('/tmp/.X11-unix/X%d' % display) and os.path.exists(fb)):
            if xvfb.poll() is not None or time.monotonic() > deadline:
                pytest.skip('no display can be made: Xvfb :%d did not start (see %s)' % (display, log.name))
            time.sleep(0.2)
        master = procs.start(['rosmaster', '--core', '-p', str(port)], env, log)
        test_dir = os.path.join(REPO, 'test')
        publisher = procs.start([sys.executable, '-c', PUBLISHER], dict(env, PYTHONPATH=os.pathsep.join(
            [test_dir] + [p for p in env.get('PYTHONPATH', '').split(os.pathsep) if p])), log)
        # The saved config without its Displays panel, so that the 3D view fills the window
        # and no blue or green of the user interface counts as a marker.
        with open(os.path.join(REPO, 'config', 'adaptive_autonomy.rviz')) as f:
            config = f.read()
        panels = config[:config.index('Preferences:')]
        config = config.replace(panels, 'Panels: []\n')
        config_path = str(tmp_path / 'view.rviz')
        with open(config_path, 'w') as f:
            f.write(config)
        rviz = procs.start(['rviz', '-d', config_path], env, log)
        # Colours the hand-built state shows (test_view.hand_built): two robots in their colours
        # (and the tasks they own), a completed task, a task completed twice, both ranges.
        colours = {'completed': view.TASK_COLOURS[view.COMPLETED], 'twice': view.TASK_COLOURS[view.COMPLETED_TWICE],
                   'robot1': view.ROBOT_COLOURS[0], 'robot2': view.ROBOT_COLOURS[1],
                   'min_dist': view.RANGE_COLOURS['min_dist'], 'max_dist': view.RANGE_COLOURS['max_dist']}
        counts = {}

        def scene(rows):
            return rows[TOOLBAR:HEIGHT - STATUS_BAR]

        def drawn():
            counts.update(count_colours(scene(read_xwd(fb)[2]), colours))
            return all(n >= MIN_PIXELS for n in counts.values())
        wait_for(drawn, 180.0, lambda: 'RViz to draw the markers (pixels per colour: %s)' % counts,
                 [('Xvfb', xvfb), ('rosmaster', master), ('marker publisher', publisher), ('rviz', rviz)])
        rows = read_xwd(fb)[2]
        save_png(rows, os.environ.get('VIEW_SCREENSHOT') or str(tmp_path / 'view.png'))
        counts = count_colours(scene(rows), colours)
        assert all(n >= MIN_PIXELS for n in counts.values()), counts
    finally:
        procs.stop()
        log.close()
