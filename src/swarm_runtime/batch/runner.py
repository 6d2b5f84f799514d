"""One batch scenario: build every node of the launch in one process, run it, say how it ended.

``BatchRun(args).run()`` returns the exit status of ``run_scenario``; the verdict decides it:

  0  MISSION VERIFIED: the monitor ended the run verified, or the verdict had reached the clock
     when the run reached ``duration`` (swarm_main.nodes.clock.Clock.end_status)
  1  not verified: the monitor ended it with MISSION NOT VERIFIED (``time_limit``), or the run
     reached ``duration`` without a MISSION VERIFIED verdict (also a scenario without a monitor)
  2  a node stopped at start-up on a bad parameter or mission file (one line names it)
  3  a node raised (the traceback and the node are printed), or ended with another code (any
     node but the monitor, whatever its code)

The runner is the clock: there is no clock loop and no ``/clock``. The registry's ``clock``
class is built like any node (it checks the clock's parameters and publishes the latched
``/scenario`` description); the runner adds the clock's other duties on the clock's context:
``/scenario/progress`` once a sim second with a sim-only line (``sim T s, N/M tasks done at
BASE``; no wall value may reach the bag) and, on the screen only, the live progress line
``progress: sim T s, real-time factor F, ...`` every ``/clock/progress_period`` wall seconds.
"""
import contextlib
import gc
import re
import sys
import time
import traceback

from std_msgs.msg import String

from swarm_runtime import diagnostics, node_table
from swarm_runtime.batch.core import (DEBUG, ERROR, FATAL, INFO, LEVEL_NAMES, WARN, BatchContext, Bus,
                                   EventStorm, Scheduler, serialize)
from swarm_runtime.batch.paramtree import scenario_tree
from swarm_runtime.params import ParamError
from swarm_runtime.contract import MISSING

# Nodes whose output the launch sends to the screen (output="screen"); the others' lines go
# only to /rosout in the bag, as in a live run they go only to the log files.
SCREEN_NODES = node_table.screen_nodes()
# With a log file, the console shows these lines (scripts/run_scenario's PROGRESS and VERDICT).
CONSOLE = re.compile(r'^(progress: |clock: reached duration|monitor: (Mission |Completed per robot|'
                     r'Unfinished tasks|Task \d+ completed by more|MISSION))')


def exit_status(name, code):
    """run_scenario's status for the first node to end (``name``) with ``code``: the monitor's
    0 (verified) or 1 (not verified), 2 for a bad parameter, else 3."""
    if name == 'monitor' and code in (0, 1):
        return code
    return 2 if code == 2 else 3


def duration_status(clock_node):
    """The status of a run that reached ``duration``: the clock's (the verdict's), or 1 without
    a clock that follows the verdict."""
    end_status = getattr(clock_node, 'end_status', None)
    return end_status() if end_status is not None else 1


class Interrupted(Exception):
    """Ctrl-C or SIGTERM reached a run (``BatchRun.interrupt``): the loop stopped between two
    events, the bag is closed, no shutdown hook ran (no verdict: the mission did not end)."""


# The cyclic garbage collector's generation thresholds during the event loop (CPython's
# defaults: 700, 10, 10). A run allocates message objects at a high rate, nearly all freed by
# reference counting, and the defaults scan the young objects every 700 allocations (15 % of a
# 100-AUV run's CPU). The nodes built before the loop are frozen out of every scan.
GC_THRESHOLDS = (50000, 20, 10)


@contextlib.contextmanager
def collector_tuned(thresholds=GC_THRESHOLDS):
    """The event loop with ``thresholds`` and what exists before it frozen; both undone after."""
    before = gc.get_threshold()
    gc.collect()
    gc.freeze()
    gc.set_threshold(*thresholds)
    try:
        yield
    finally:
        gc.set_threshold(*before)
        gc.unfreeze()


class BatchRun(object):
    """``args``: scenario.launch arguments as text (every one: agents, channel, speed, seed,
    duration, bag, step, mission, time_limit). ``bag``: path to record to, or None.
    ``nodes``: [(namespace, node name)] to build instead of the launch's set; ``classes``:
    {node name: class} instead of swarm_runtime.node_table (both for tests). ``keep_records``:
    the recorder also holds every message in memory (``recorder.records``), with or without a
    bag, for an analysis without a bag (swarm_runtime.batch.seed); a function of the topic: the
    bytes only of the topics it accepts (recorder.Recorder). ``check_received``: fail the
    run (status 3) when a node modifies a message it received (core.Bus; slower, for tests)."""

    PROGRESS_PERIOD = 1.0    # sim s between /scenario/progress messages

    def __init__(self, args, bag=None, screen=None, verbose=False, nodes=None, classes=None, log_file=None,
                 keep_records=False, check_received=False):
        self.args = dict(args)
        self.screen = screen if screen is not None else sys.stdout
        self.log_file = log_file
        self.verbose = verbose
        self.tree, launch_nodes = scenario_tree(self.args)
        self.node_list = list(nodes) if nodes is not None else launch_nodes
        self.classes = classes
        self.scheduler = Scheduler()
        self.recorder = None
        if bag or keep_records:
            from swarm_runtime.batch.recorder import Recorder
            self.recorder = Recorder(bag or None, keep=keep_records)
        self.bus = Bus(self.scheduler, self.recorder, check_received=check_received)
        self.contexts = []
        self.config_keys = {}
        self.nodes = {}
        self.first_end = None       # (node name, code, reason) of the first node to end
        self.status = None
        self.log_seq = {}
        self.agg_seq = 0
        self.mission_progress = ''
        self.clock_node = None
        self.wall_start = None
        self.last_screen_progress = None
        duration = float(self.args.get('duration') or 0)
        self.duration = duration if duration > 0 else None
        self.interrupted = False

    # -- building -------------------------------------------------------------------------
    def node_class(self, name):
        if self.classes is not None:
            return self.classes.get(name)
        return node_table.node_class(name) if name in node_table.NODES else None

    def context(self, namespace, name):
        ctx = BatchContext(name, namespace, self.bus, self.tree, self)
        self.contexts.append(ctx)
        return ctx

    def build(self):
        """Build the clock and every node; False (and ``status`` set) if one failed."""
        clock = self.context('', 'clock')
        self.clock_ctx = clock
        for ns, name in [('', 'clock')] + self.node_list:
            ctx = clock if name == 'clock' and ns == '' else self.context(ns, name)
            cls = self.node_class(name)
            if cls is None:
                if name == 'clock':
                    continue
                return self.fail(3, 'batch: no node class for %s' % ctx.full_name)
            self.bus.current = ctx
            try:
                diagnostics.attach(ctx)
                self.nodes[ctx.full_name] = cls(ctx) if self.classes is not None else node_table.build(name, ctx)
                diagnostics.start(ctx, self.nodes[ctx.full_name])
            except ParamError as err:
                return self.fail(2, '%s: %s' % (ctx.full_name, err))
            except Exception:
                return self.fail(3, 'batch: node %s raised while starting:\n%s'
                                 % (ctx.full_name, traceback.format_exc().rstrip()))
            self.check_unread(ctx, cls)
        self.check_wiring()
        # The clock class publishes the latched /scenario description itself (at sim 0) and
        # follows the mission progress; without it (toy scenarios) the runner follows it.
        self.clock_node = self.nodes.get('/clock')
        if self.clock_node is None:
            clock.subscribe('/scenario/mission_progress', String, self.on_mission_progress, required=False)
        self.progress_pub = clock.publisher('/scenario/progress', String, latch=True, queue_size=1)
        clock.timer(self.PROGRESS_PERIOD, self.on_progress)
        return True

    def check_unread(self, ctx, cls):
        """Warn about private parameters no node reads (misspelt keys), as the rospy runtime does."""
        from swarm_runtime import contract as runtime
        private = self.tree.get(ctx.resolve('~'))
        if private is MISSING or not isinstance(private, dict) or not hasattr(runtime, 'unread_params'):
            return
        # a class given for a test says which config files it shares; the table knows the others'
        files = getattr(cls, 'SHARED_CONFIG', ()) if self.classes is not None else node_table.shared_config(ctx.name)
        files = tuple(files)
        shared = self.config_keys.get(files)
        if shared is None:   # one parse per set of files, not one per node
            shared = self.config_keys[files] = runtime.config_keys(files)
        for key in runtime.unread_params(sorted(private), ctx.read_private, shared):
            ctx.logwarn('%s: parameter ~%s is set but no node reads it (misspelt?)', ctx.full_name, key)

    def check_wiring(self):
        """The batch form of the start-up wiring wait: every required subscription has a
        publisher in the scenario (a topic name typo would otherwise go silent)."""
        for ctx in self.contexts:
            for topic, _, required in ctx.subscriptions:
                if required and not self.bus.topic(topic).publishers:
                    ctx.logwarn('%s: no node of this scenario publishes %s', ctx.full_name, topic)

    def fail(self, status, line):
        self.status = status
        sys.stderr.write(line + '\n')
        if self.log_file is not None:
            self.log_file.write(line + '\n')
        return False

    # -- running --------------------------------------------------------------------------
    def run(self):
        """Build, run until a node ends the run (or ``duration``), run the shutdown hooks,
        close the bag; returns the exit status."""
        try:
            if self.build():
                self.wall_start = self.last_screen_progress = time.monotonic()
                with collector_tuned():
                    self.loop()
            self.finish()
        finally:
            if self.recorder is not None:
                self.recorder.close()
        return self.status

    def interrupt(self):
        """From a signal handler: stop after the current event (a bag write is never cut)."""
        self.interrupted = True
        self.scheduler.stop()

    def loop(self):
        try:
            self.scheduler.run(until=self.duration)
            if self.interrupted:
                raise Interrupted()
        except Interrupted:
            raise
        except EventStorm as err:
            self.fail(3, 'batch: %s (last callback: %s)' % (err, self.bus.current.full_name))
        except Exception:
            self.fail(3, 'batch: node %s raised at sim %.3f s:\n%s'
                      % (self.bus.current.full_name, self.scheduler.now, traceback.format_exc().rstrip()))
        if self.status is None and self.first_end is None and self.duration is not None:
            self.clock_ctx.loginfo('clock: reached duration %.1f s sim', self.scheduler.now)

    def finish(self):
        if self.status is None:
            self.status = (exit_status(self.first_end[0], self.first_end[1]) if self.first_end
                           else duration_status(self.clock_node))
        if self.status == 2 and self.first_end is None:
            return    # nothing ran
        for ctx in self.contexts:
            try:
                ctx.run_shutdown_hooks()
            except Exception:
                self.fail(3, 'batch: node %s raised while shutting down:\n%s'
                          % (ctx.full_name, traceback.format_exc().rstrip()))
        if self.first_end and self.status == 3 and self.first_end[1] not in (0, 1, 2):
            sys.stderr.write('batch: node %s ended with exit code %s\n' % (self.first_end[0], self.first_end[1]))

    def on_node_shutdown(self, ctx, code, reason):
        if self.first_end is None:
            self.first_end = (ctx.name, code, reason)
            self.scheduler.stop()

    # -- the clock's progress -------------------------------------------------------------
    def on_mission_progress(self, msg):
        self.mission_progress = msg.data

    def progress_line(self, now, factor):
        if self.clock_node is not None:
            return self.clock_node.progress_line(now, factor)
        line = 'sim %.1f s' % now
        if factor is not None:
            line += ', real-time factor %.2f' % factor
        return line + (', ' + self.mission_progress if self.mission_progress else '')

    def on_progress(self, now):
        # The bag gets the sim-only line; the real-time factor goes to the screen only.
        self.progress_pub.publish(String(data=self.progress_line(now, None)))
        period = self.tree.get('/clock/progress_period')
        if period is MISSING or not period:
            return
        wall = time.monotonic()
        if wall - self.last_screen_progress >= period:
            self.last_screen_progress = wall
            factor = now / max(wall - self.wall_start, 1e-9)
            self.print_line(INFO, 'progress: ' + self.progress_line(now, factor))

    # -- logging --------------------------------------------------------------------------
    def print_line(self, level, text, screen_node=True):
        """A log line as rospy prints it. With a log file every line goes there and the screen
        gets what run_scenario's console shows (progress, the verdict, errors)."""
        line = '[%s] [%.6f, %.6f]: %s\n' % (LEVEL_NAMES[level], time.time(), self.scheduler.now, text)
        if self.log_file is not None:
            self.log_file.write(line)
            show = self.verbose or level >= ERROR or CONSOLE.match(text)
        else:
            show = self.verbose or screen_node
        if show:
            stream = sys.stderr if level >= ERROR else self.screen
            stream.write(line)
            stream.flush()

    def log(self, ctx, level, text, where):
        self.print_line(level, text, ctx.name in SCREEN_NODES)
        if self.recorder is not None:
            self.record_log(ctx, level, text, where)

    def record_log(self, ctx, level, text, where):
        from rosgraph_msgs.msg import Log
        import genpy
        seq = self.log_seq.get(ctx.full_name, 0) + 1
        self.log_seq[ctx.full_name] = seq
        msg = Log(level=level, name=ctx.full_name, msg=text, file=where[0], function=where[1],
                  line=where[2], topics=sorted(ctx.publications + ['/rosout']))
        msg.header.stamp = genpy.Time.from_sec(self.scheduler.now)
        msg.header.seq = seq
        now = self.scheduler.now
        self.recorder.write('/rosout', Log, serialize(msg), now, ctx.full_name, False)
        self.agg_seq += 1
        msg.header.seq = self.agg_seq
        self.recorder.write('/rosout_agg', Log, serialize(msg), now, '/rosout', False)


__all__ = ['BatchRun', 'Interrupted', 'exit_status', 'duration_status', 'DEBUG', 'INFO', 'WARN', 'ERROR', 'FATAL']
