"""PNG figures from the series in ``analysis.metrics`` (matplotlib, Agg canvas, no pyplot).

Every function draws one line per agent, writes the PNG and returns what it plotted as
``{label: (xs, ys)}``, read back from the drawn lines, so a test can check the figure itself.
"""
import math

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

TIME_LABEL = 'Time since bag start [s]'


def plot_lines(series, path, title, ylabel, step=False, hlines=(), xlabel=TIME_LABEL,
               legend_title=None):
    """Draw ``series`` {label: [(t, v), ...]} as one line each; save to ``path``.

    ``step`` draws a value as held until the next sample (for piecewise-constant signals).
    ``hlines`` is a list of (y, label) reference lines, drawn dashed and not returned.
    """
    fig = Figure(figsize=(8, 4.5), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    drawn = {}
    for label, pts in series.items():
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        line, = ax.plot(xs, ys, label=label, drawstyle='steps-post' if step else 'default',
                        marker='.' if len(xs) < 30 else None)
        drawn[label] = line
    for y, label in hlines:
        if y is not None and math.isfinite(y):
            ax.axhline(y, linestyle='--', linewidth=0.8, color='grey')
            ax.annotate(label, (0.0, y), xycoords=('axes fraction', 'data'), fontsize=8,
                        color='grey', va='bottom')
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if drawn:
        ax.legend(loc='best', fontsize=9, title=legend_title)
    else:
        ax.text(0.5, 0.5, 'no data recorded', transform=ax.transAxes, ha='center')
    fig.tight_layout()
    fig.savefig(path)
    return {label: (list(map(float, line.get_xdata())), list(map(float, line.get_ydata())))
            for label, line in drawn.items()}


def pagerank_figure(pagerank, path):
    """PageRank over time, one line per agent (thesis figures 7, 9-11)."""
    return plot_lines(pagerank, path, 'PageRank over time', 'PageRank (share of authority) [-]',
                      legend_title='agent')


def task_utility_figure(task_utility, path):
    """Utility of the task each robot executes, 0 when idle (thesis figure 8)."""
    return plot_lines(task_utility, path, 'Individual task utility over time',
                      'Task utility (effective value / travel distance) [1/m]', step=True,
                      legend_title='robot')


def nearest_neighbour_figure(nearest, path, min_dist=None, max_dist=None):
    """Distance to the nearest other robot (thesis figures 20, 34), with the channel's limits."""
    hlines = [(min_dist, 'min_dist: full bandwidth below'), (max_dist, 'max_dist: no link beyond')]
    return plot_lines(nearest, path, 'Distance to nearest neighbour over time',
                      'Distance to nearest robot [m]', hlines=hlines, legend_title='robot')


def trust_figure(agent, trust, path):
    """Outgoing trust ``agent`` gives each other agent (thesis figures 16-18, 22-24, 29-39)."""
    return plot_lines(trust, path, '%s: outgoing trust' % agent,
                      'Normalised trust given [-]', step=True, legend_title='trust given to')
