"""Faults of the simulated world: lost robots, blacked-out links, extra loss. No ROS.

A fault file is YAML with one list, ``faults``; each entry is a mapping whose first key names its
kind. Times are sim seconds since the clock started; an interval ``from``..``to`` holds for
``from <= t < to``. The kinds (``KINDS``, one ``FaultKind`` each):

``{lose: robot2, at: 100}`` / ``{lose: robot2, at: 100, until: 300}``
    From ``at`` (until ``until``, if given: the robot comes back) the robot is lost: the vehicle
    simulator stops it where it is and its modem is dead, so nothing it sends leaves and nothing
    reaches it. Its nodes keep running; it does not know it is lost.
``{blackout: [robot1, BASE], from: 200, to: 260}``
    That link carries nothing, in both directions.
``{blackout: BASE, from: 100, to: 400}``
    Every link of one agent (its modem goes quiet; the vehicle still moves).
``{blackout: all, from: 150, to: 210}``
    Every link.
``{loss: 0.5, from: 300, to: 400}`` / ``{loss: 0.5, from: 300, to: 400, link: [robot1, BASE]}``
    An extra loss probability on every link (or on one link, both directions), on top of the
    channel's own distance loss; several overlapping ones combine as independent draws.
    globalsync counts these drops as ``fault``, not ``loss``, so ``dropped_loss`` stays the
    thesis's distance model.

``to`` may be left out for a blackout or a loss: then it lasts to the end of the run.

``parse_faults(data, agents)`` (and ``fault_file.load_faults(path, agents)``, which knows the
adversaries' kinds too) check the file like a mission file:
a bad entry raises ParamError with one line naming the file, the entry's number and the entry.
The resulting ``FaultSchedule`` answers sim-time queries (``is_lost``, ``link_blocked``,
``extra_loss``) and lists the start and end events (``events``) that globalsync publishes on
``/scenario/faults``.

Adding a kind (e.g. the wire format's intruder): write a ``Fault`` subclass that overrides what it
affects (``blocks``, ``loss``, ``stops``), a parser ``fn(entry, agents) -> Fault`` that raises
``FaultError(reason)`` for a bad entry (use ``interval``, ``agent`` and ``keys``), and call
``register('name', parser, 'one-line doc')``. The checker, the events and the queries then know
it; nodes that should react to it read the schedule's faults of that kind (``of_kind``).
"""
from collections import OrderedDict, namedtuple

import yaml

from swarm_runtime import checks
from swarm_runtime.params import ParamError

ALL = 'all'

# One start or end of a fault: time (sim s), kind, subject (text), starting (bool), entry number.
FaultEvent = namedtuple('FaultEvent', 'time kind subject starting index')


class FaultError(ValueError):
    """A bad fault entry; the reason, without the entry's position (added by parse_faults)."""


class Fault(object):
    """One fault: kind, subject (text), start and end (None = to the end of the run)."""

    kind = None

    def __init__(self, subject, start, end):
        self.subject, self.start, self.end = subject, start, end

    def active(self, t):
        return self.start <= t and (self.end is None or t < self.end)

    def blocks(self, src, dst, t):
        """True if the link src -> dst carries nothing at t."""
        return False

    def loss(self, src, dst, t):
        """Extra loss probability of the link src -> dst at t."""
        return 0.0

    def stops(self, robot, t):
        """True if the vehicle `robot` is stopped at t."""
        return False

    def __repr__(self):
        return '%s(%s, %s..%s)' % (type(self).__name__, self.subject, self.start, self.end)


class Lose(Fault):
    kind = 'lose'

    def blocks(self, src, dst, t):
        return (src == self.subject or dst == self.subject) and self.active(t)

    def stops(self, robot, t):
        return robot == self.subject and self.active(t)


class Blackout(Fault):
    kind = 'blackout'

    def __init__(self, subject, start, end, pair=None, agent=None):
        Fault.__init__(self, subject, start, end)
        self.pair, self.agent = pair, agent

    def covers(self, src, dst):
        if self.pair is not None:
            return {src, dst} == self.pair
        if self.agent is not None:
            return self.agent in (src, dst)
        return True

    def blocks(self, src, dst, t):
        return self.active(t) and self.covers(src, dst)


class ExtraLoss(Blackout):
    kind = 'loss'

    def __init__(self, subject, start, end, probability, pair=None):
        Blackout.__init__(self, subject, start, end, pair=pair)
        self.probability = probability

    def blocks(self, src, dst, t):
        return False

    def loss(self, src, dst, t):
        return self.probability if self.active(t) and self.covers(src, dst) else 0.0


# -- helpers for parsers

def _number(entry, key, required=True):
    value = entry.get(key)
    if value is None:
        if required:
            raise FaultError('missing %r' % key)
        return None
    if not checks.is_finite(value) or value < 0:
        raise FaultError('%r must be a number >= 0 (sim s), got %r' % (key, value))
    return float(value)


def keys(entry, allowed):
    """Raise FaultError for a key not in `allowed`."""
    unknown = [k for k in entry if k not in allowed]
    if unknown:
        raise FaultError('unknown key %r (valid: %s)' % (unknown[0], ', '.join(allowed)))


def interval(entry, start_key='from', end_key='to', end_required=False):
    """(start, end or None) from an entry, end > start."""
    start = _number(entry, start_key)
    end = _number(entry, end_key, required=end_required)
    if end is not None and end <= start:
        raise FaultError('%r (%g) must be after %r (%g)' % (end_key, end, start_key, start))
    return start, end


def agent(name, agents, what='agent'):
    if not isinstance(name, str) or name not in agents:
        raise FaultError('unknown %s %r (agents: %s)' % (what, name, ', '.join(agents)))
    return name


def _pair(value, agents, key):
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise FaultError('%r must be two agents [a, b], got %r' % (key, value))
    a, b = (agent(v, agents) for v in value)
    if a == b:
        raise FaultError('%r names %s twice' % (key, a))
    return a, b


# -- the kinds

def parse_lose(entry, agents):
    keys(entry, ('lose', 'at', 'until'))
    robot = agent(entry['lose'], agents[1:], 'robot')
    start, end = interval(entry, 'at', 'until')
    return Lose(robot, start, end)


def parse_blackout(entry, agents):
    keys(entry, ('blackout', 'from', 'to'))
    start, end = interval(entry)
    target = entry['blackout']
    if target == ALL:
        return Blackout(ALL, start, end)
    if isinstance(target, str):
        return Blackout(agent(target, agents), start, end, agent=target)
    a, b = _pair(target, agents, 'blackout')
    return Blackout('%s<->%s' % (a, b), start, end, pair={a, b})


def parse_loss(entry, agents):
    keys(entry, ('loss', 'from', 'to', 'link'))
    p = entry['loss']
    if isinstance(p, bool) or not isinstance(p, (int, float)) or not 0.0 < p <= 1.0:
        raise FaultError("'loss' must be a probability in (0, 1], got %r" % (p,))
    start, end = interval(entry)
    if 'link' in entry:
        a, b = _pair(entry['link'], agents, 'link')
        return ExtraLoss('%g on %s<->%s' % (p, a, b), start, end, float(p), pair={a, b})
    return ExtraLoss('%g on all' % p, start, end, float(p))


FaultKind = namedtuple('FaultKind', 'name parse doc')
KINDS = OrderedDict()


def register(name, parse, doc):
    """Add a fault kind: entries whose first key is `name` are parsed with parse(entry, agents)."""
    KINDS[name] = FaultKind(name, parse, doc)


register('lose', parse_lose, '{lose: ROBOT, at: T[, until: T2]}: the robot stops, its modem is dead')
register('blackout', parse_blackout, '{blackout: all | AGENT | [A, B], from: T[, to: T2]}: links carry nothing')
register('loss', parse_loss, '{loss: P, from: T[, to: T2][, link: [A, B]]}: extra loss probability')


# -- the schedule

class FaultSchedule(object):
    """The checked faults of a run, answering sim-time queries."""

    def __init__(self, faults=()):
        self.faults = list(faults)

    def __bool__(self):
        return bool(self.faults)

    def of_kind(self, kind):
        return [f for f in self.faults if f.kind == kind]

    def is_lost(self, robot, t):
        """The robot is stopped (lost) at sim time t."""
        return any(f.stops(robot, t) for f in self.faults)

    def link_blocked(self, src, dst, t):
        """The link src -> dst carries nothing at t (a lost end or a blackout)."""
        return any(f.blocks(src, dst, t) for f in self.faults)

    def extra_loss(self, t, src=None, dst=None):
        """Combined extra loss probability at t (of the link src -> dst; without a link, of the
        faults that cover every link)."""
        keep = 1.0
        for f in self.faults:
            if src is None:
                p = f.loss('', '', t) if getattr(f, 'pair', None) is None else 0.0
            else:
                p = f.loss(src, dst, t)
            keep *= 1.0 - p
        return 1.0 - keep

    def events(self):
        """Every start and end, in time order (ends before starts at the same time)."""
        out = []
        for i, f in enumerate(self.faults):
            out.append(FaultEvent(f.start, f.kind, f.subject, True, i + 1))
            if f.end is not None:
                out.append(FaultEvent(f.end, f.kind, f.subject, False, i + 1))
        return sorted(out, key=lambda e: (e.time, e.starting, e.index))


def parse_faults(data, agents, source='fault file'):
    """Check a loaded fault file -> FaultSchedule. agents: [BASE, robot1, ...] (BASE first).

    Raises ParamError with one line: the source, the entry's number (from 1) and the entry."""
    if data is None:
        return FaultSchedule()
    if not isinstance(data, dict) or set(data) != {'faults'}:
        raise ParamError('%s: expected a mapping with one key, faults (a list)' % source)
    entries = data['faults'] or []
    if not isinstance(entries, list):
        raise ParamError('%s: faults must be a list' % source)
    faults = []
    for i, entry in enumerate(entries, 1):
        try:
            if not isinstance(entry, dict) or not entry:
                raise FaultError('not a mapping')
            name = next(iter(entry))
            kind = KINDS.get(name)
            if kind is None:
                found = [k for k in entry if k in KINDS]
                if not found:
                    raise FaultError('no fault kind (valid: %s)' % ', '.join(KINDS))
                kind = KINDS[found[0]]
            if sum(1 for k in entry if k in KINDS) > 1:
                raise FaultError('more than one fault kind')
            faults.append(kind.parse(entry, list(agents)))
        except FaultError as err:
            raise ParamError('%s: fault %d %s: %s' % (source, i, _flow(entry), err))
    return FaultSchedule(faults)


def _flow(entry):
    if not isinstance(entry, dict):
        return repr(entry)
    return yaml.safe_dump(entry, default_flow_style=True, width=1000).strip()
