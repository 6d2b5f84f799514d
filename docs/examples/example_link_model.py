"""A link model with a smooth loss curve (an example for docs/extending.md, not the thesis's).

``swarm_main.channel.model.LinkModel`` is the thesis's linear model: below ``min_dist`` unlimited,
from ``min_dist`` to ``max_dist`` the bit rate falls and the loss rises linearly, nothing gets
through at or beyond ``max_dist``. The channel (``Channel``) asks a model only four things:
``min_dist`` (an attribute: is there an unlimited zone?), ``unlimited(d)``, ``bps(d)`` and
``loss(d)``. This subclass keeps the linear bit rate and replaces the loss by a logistic curve:
loss stays low over most of the band and rises steeply near its end.

    loss(d) = max_loss * (s(d) - s(min_dist)) / (s(max_dist) - s(min_dist))
    s(d)    = 1 / (1 + exp(-(d - mid) / width))

with ``mid`` the distance of the steepest rise (default: 3/4 of the way from min_dist to max_dist)
and ``width`` its scale in metres: the loss is 0 at ``min_dist`` and tends to ``max_loss`` towards
``max_dist`` (where, as in the linear model, nothing gets through any more).
"""
import math

from swarm_main.channel.model import LinkModel
from swarm_runtime.params import check


class LogisticLossLinkModel(LinkModel):
    def __init__(self, min_dist, max_dist, max_bps, max_loss=0.0, mid=None, width=1.0):
        super().__init__(min_dist, max_dist, max_bps, max_loss)
        if not (math.isfinite(self.min_dist) and math.isfinite(self.max_dist)):
            raise ValueError('a logistic loss needs finite min_dist and max_dist, got %r and %r'
                             % (min_dist, max_dist))
        if mid is None:
            mid = self.min_dist + 0.75 * (self.max_dist - self.min_dist)
        self.mid = check('mid', mid, float, low=self.min_dist, high=self.max_dist)
        self.width = check('width', width, float, low=0.0, low_open=True)

    def _raw(self, distance):
        z = (distance - self.mid) / self.width
        if z >= 0.0:     # the two forms keep exp() from overflowing for a narrow width
            return 1.0 / (1.0 + math.exp(-z))
        return math.exp(z) / (1.0 + math.exp(z))

    def loss(self, distance):
        if self.unlimited(distance):
            return 0.0
        if not self.in_range(distance):
            return 1.0
        low, high = self._raw(self.min_dist), self._raw(self.max_dist)
        return self.max_loss * (self._raw(distance) - low) / (high - low)
