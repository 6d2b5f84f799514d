"""PNG figures from the series in ``analysis.metrics`` and ``analysis.derived`` (matplotlib, Agg
canvas, no pyplot).

Every function draws one line per agent, writes the PNG and returns what it plotted as
``{label: (xs, ys)}``, read back from the drawn lines, so a test can check the figure itself.

Each agent keeps its colour in every figure (BASE black, robotN the Nth colour of the cycle), and
its own line style and marker (by its number), so lines that lie on top of each other (two robots
are each other's nearest neighbour) stay visible. Legends sit outside the axes.

Above ``MAX_LINES`` agents a per-agent figure shows, instead of one line each, the median over
the agents, their 10-90 % band and the ``EXTREMES`` agents farthest from the median
(``derived.agent_quantiles``); what it plotted is then keyed 'median', 'p10', 'p90' and the
extreme agents' names. BASE's line in the nearest-neighbour figure is always drawn.
"""
import math
import re

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from analysis.derived import agent_quantiles
from analysis.metrics import MAX_LINES

TIME_LABEL = 'sim time [s] (since the clock started)'
BAG_TIME_LABEL = 'time since the bag start [s] (bag not on sim time)'
_STYLES = ('-', '--', '-.', ':')
_MARKERS = ('o', 's', '^', 'v', 'D', 'P', 'X', '*')
_MARKS_PER_LINE = 12
EXTREMES = 3


def colour(name):
    """BASE black, robotN 'C(N-1)', anything else the cycle by its order of appearance."""
    if str(name).startswith('BASE'):
        return 'black'
    m = re.search(r'(\d+)$', str(name))
    return 'C%d' % ((int(m.group(1)) - 1) % 10) if m else None


def style_index(name, fallback):
    """BASE 0, robotN N, anything else ``fallback``: an agent keeps its line style everywhere."""
    if str(name).startswith('BASE'):
        return 0
    m = re.search(r'(\d+)$', str(name))
    return int(m.group(1)) if m else fallback


def _style(i, n_points):
    """Line style, marker and marker spacing for style index i; markers are offset per index so
    that coinciding lines show every marker."""
    every = max(1, n_points // _MARKS_PER_LINE)
    return {'linestyle': _STYLES[i % len(_STYLES)], 'marker': _MARKERS[i % len(_MARKERS)],
            'markersize': 4, 'markevery': (min(i * max(1, every // 4), max(n_points - 1, 0)), every),
            'linewidth': max(0.8, 2.2 - 0.4 * i)}


def _new_axes():
    fig = Figure(figsize=(9, 4.5), dpi=100)
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot(1, 1, 1)


_FAULT_MARKS = []   # [(start, end or None, label)] of the run being drawn (set_fault_marks)


def set_fault_marks(spans):
    """Mark these faults (analysis.derived.fault_spans) on every figure drawn from now on."""
    _FAULT_MARKS[:] = [(s['start'], s['end'], 'fault %d: %s %s' % (s['index'], s['kind'], s['subject']))
                       for s in (spans or []) if s.get('start') is not None]


def _mark_faults(ax):
    """A shaded band per fault (its start to its end, or to the right edge), named in the legend."""
    if not _FAULT_MARKS:
        return
    right = ax.get_xlim()[1]
    for i, (start, end, label) in enumerate(_FAULT_MARKS):
        ax.axvspan(start, right if end is None else end, color=('red', 'orange', 'purple', 'brown')[i % 4],
                   alpha=0.12, label=label)
        ax.axvline(start, color='red', linewidth=0.8, alpha=0.6)
    ax.set_xlim(right=right)


def _finish(fig, ax, path, title, xlabel, ylabel, drawn, legend_title, note=None):
    _mark_faults(ax)
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if drawn:   # also names the reference lines of _hlines
        ax.legend(loc='upper left', bbox_to_anchor=(1.01, 1.0), fontsize=9, title=legend_title,
                  borderaxespad=0.0)
    else:
        ax.text(0.5, 0.5, 'no data recorded', transform=ax.transAxes, ha='center')
    if note:
        ax.text(0.0, -0.16, note, transform=ax.transAxes, fontsize=8, color='dimgrey', va='top')
    fig.savefig(path, bbox_inches='tight')
    return {label: (list(map(float, line.get_xdata())), list(map(float, line.get_ydata())))
            for label, line in drawn.items()}


def _hlines(ax, hlines):
    """Dashed grey reference lines, named in the legend (outside the data), not returned."""
    for i, (y, label) in enumerate(hlines):
        if y is not None and math.isfinite(y):
            ax.axhline(y, linestyle=('--', '-.', ':')[i % 3], linewidth=0.9, color='grey', label=label)


def _quantile_lines(ax, series, step=False, what='agents'):
    """The median, the 10-90 % band and the EXTREMES agents farthest from the median of
    ``series`` {label: [(t, v)]}; returns {'median', 'p10', 'p90', extreme label: Line2D}."""
    qs, extremes = agent_quantiles(series, (0.1, 0.5, 0.9), EXTREMES)
    xs = [p[0] for p in qs[0.5]]
    draw = 'steps-post' if step else 'default'
    lo, hi = [p[1] for p in qs[0.1]], [p[1] for p in qs[0.9]]
    ax.fill_between(xs, lo, hi, step='post' if step else None, color='lightsteelblue', alpha=0.6, linewidth=0,
                    label='10-90 %% of the %d %s' % (len(series), what))
    drawn = {}
    for key, ys in (('p10', lo), ('p90', hi)):
        drawn[key], = ax.plot(xs, ys, color='steelblue', linewidth=0.5, drawstyle=draw, label='_' + key)
    drawn['median'], = ax.plot(xs, [p[1] for p in qs[0.5]], color='midnightblue', linewidth=2.2, drawstyle=draw,
                               label='median of the %d %s' % (len(series), what))
    for label in extremes:
        pts = series[label]
        drawn[label], = ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour(label), linewidth=0.9,
                                drawstyle=draw, label='%s (far from the median)' % label)
    return drawn


def plot_lines(series, path, title, ylabel, step=False, hlines=(), xlabel=TIME_LABEL,
               legend_title=None, note=None, keep=()):
    """Draw ``series`` {label: [(t, v), ...]} as one line each (above MAX_LINES series, other than
    those in ``keep``: their quantiles, module docstring); save to ``path``.

    ``step`` draws a value as held until the next sample (for piecewise-constant signals).
    ``hlines`` is a list of (y, label) reference lines, drawn dashed and not returned.
    """
    fig, ax = _new_axes()
    drawn = {}
    many = {k: v for k, v in series.items() if k not in keep and v}
    if len(many) > MAX_LINES:
        drawn.update(_quantile_lines(ax, many, step))
        series = {k: v for k, v in series.items() if k in keep}
    for i, (label, pts) in enumerate(series.items()):
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        line, = ax.plot(xs, ys, label=label, color=colour(label),
                        drawstyle='steps-post' if step else 'default',
                        **_style(style_index(label, i), len(xs)))
        drawn[label] = line
    _hlines(ax, hlines)
    return _finish(fig, ax, path, title, xlabel, ylabel, drawn, legend_title, note)


def pagerank_figure(pagerank, path, centralised=None, floor=None, xlabel=TIME_LABEL):
    """Each agent's own PageRank (thesis figures 7, 9-11), solid, and the centralised PageRank of
    the same trust tables (``derived.centralised_pagerank``), dotted steps in the same colour and
    labelled '<agent> centralised'; ``floor`` = (1 - d)/N as a reference line. Above MAX_LINES
    agents: the quantiles of the own PageRanks, the extreme agents, and the median of the
    centralised PageRank (dotted, 'centralised median')."""
    fig, ax = _new_axes()
    drawn = {}
    if len([a for a, pts in pagerank.items() if pts]) > MAX_LINES:
        drawn.update(_quantile_lines(ax, {a: p for a, p in pagerank.items() if p}))
        central = {a: p for a, p in (centralised or {}).items() if p}
        if central:
            qs, _ = agent_quantiles(central, (0.5,), 0)
            drawn['centralised median'], = ax.plot(
                [p[0] for p in qs[0.5]], [p[1] for p in qs[0.5]], color='midnightblue', linestyle=':',
                linewidth=1.4, drawstyle='steps-post', label='centralised PageRank, median')
        pagerank, centralised = {}, {}
    for i, (agent, pts) in enumerate(pagerank.items()):
        style = _style(style_index(agent, i), len(pts))
        style['linestyle'] = '-'    # solid: dotted is the centralised reference
        line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], label=agent, color=colour(agent),
                        **style)
        drawn[agent] = line
    for agent, pts in (centralised or {}).items():
        if pts:
            label = '%s centralised' % agent
            line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], label=label,
                            color=colour(agent), linestyle=':', linewidth=1.2,
                            drawstyle='steps-post')
            drawn[label] = line
    if floor is not None:
        _hlines(ax, [(floor, 'floor (1-d)/N = %.4g' % floor)])
    return _finish(fig, ax, path, 'PageRank over time', xlabel, 'PageRank (authority) [-]',
                   drawn, 'agent')


def task_utility_figure(task_utility, path, cap=None, above=None, xlabel=TIME_LABEL):
    """Utility of the task each robot executes, 0 when idle (thesis figure 8), already clipped at
    ``cap`` (``derived.cap_series``); samples that were above it are marked with a triangle at
    the cap. ``above``: {robot: [(t, raw value)]} of those samples (not returned as lines)."""
    fig, ax = _new_axes()
    drawn = {}
    if len([r for r, pts in task_utility.items() if pts]) > MAX_LINES:
        drawn.update(_quantile_lines(ax, {r: p for r, p in task_utility.items() if p}, step=True,
                                     what='robots'))
        task_utility = {}
    for i, (robot, pts) in enumerate(task_utility.items()):
        style = _style(style_index(robot, i), len(pts))
        if len(pts) > 2:   # markers would crowd a step line; a lone sample needs one to show
            style.pop('marker'), style.pop('markevery'), style.pop('markersize')
        line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], label=robot, color=colour(robot),
                        drawstyle='steps-post', **style)
        drawn[robot] = line
    for robot, pts in (above or {}).items():
        if pts:
            ax.plot([p[0] for p in pts], [cap] * len(pts), linestyle='none', marker='^',
                    markersize=6, color=colour(robot))
    title = 'Individual task utility over time'
    note = None
    if cap is not None:
        title += ' (capped at %g 1/m)' % cap
        _hlines(ax, [(cap, 'cap %g 1/m' % cap)])
        note = ('Task utility = effective value / travel distance (thesis Def. 3) grows as 1/distance '
                'while a robot closes on its waypoint; values above %g 1/m (triangles) are drawn at the cap.'
                % cap)
    return _finish(fig, ax, path, title, xlabel,
                   'task utility [1/m]', drawn, 'robot', note)


def nearest_neighbour_figure(nearest, path, min_dist=None, max_dist=None, xlabel=TIME_LABEL):
    """Distance to the nearest other robot (thesis figures 20, 34), and BASE's distance to its
    nearest robot (label 'BASE'), with the channel's limits."""
    hlines = [(min_dist, 'min_dist %g m: unlimited below' % min_dist if min_dist is not None else None),
              (max_dist, 'max_dist %g m: no link beyond' % max_dist if max_dist is not None else None)]
    labelled = {('BASE (to nearest robot)' if k == 'BASE' else k): v for k, v in nearest.items()}
    plotted = plot_lines(labelled, path, 'Distance to nearest neighbour over time',
                         'distance to nearest robot [m]', hlines=hlines, legend_title='agent',
                         xlabel=xlabel, keep=('BASE (to nearest robot)',))
    return {('BASE' if k == 'BASE (to nearest robot)' else k): v for k, v in plotted.items()}


def trust_figure(agent, trust, path, xlabel=TIME_LABEL):
    """Outgoing trust ``agent`` gives each other agent (thesis figures 16-18, 22-24, 29-39)."""
    return plot_lines(trust, path, '%s: outgoing trust' % agent,
                      'normalised trust given [-]', step=True, legend_title='trust given to',
                      xlabel=xlabel)
