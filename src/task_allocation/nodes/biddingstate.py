"""biddingstate (thesis B.2.4): the global bidding clock on /Biddingstate.

A simulation convenience, as the thesis says: one process sets the bidding phase for every agent
at once, which a real swarm on an acoustic channel cannot have (each vehicle would run the same
schedule on its own synchronised clock instead). Each auction round is a bidding phase of
~bid_period seconds followed by an auction phase of ~auction_period seconds
(task_allocation.tasking.BiddingClock); round 0 starts at sim time ~start.

Subscribes: none
Publishes:  /Biddingstate (std_msgs/String, latched: "bidding <round>" or "auction <round>"), at
  every phase change
Parameters (config/mission.yaml): ~bid_period, ~auction_period (s sim, > 0; mode:=improved may
  override both, swarm_runtime.options), ~start (s sim)
"""
from std_msgs.msg import String

from swarm_runtime.options import option
from task_allocation.tasking import BiddingClock, format_bidding_state


class BiddingState(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.clock = BiddingClock(option(ctx, 'bid_period', low=0.0, low_open=True),
                                  option(ctx, 'auction_period', low=0.0, low_open=True),
                                  ctx.param('~start'))
        self.pub = ctx.publisher('/Biddingstate', String, queue_size=1, latch=True)
        self.last = None
        self.on_change(ctx.now())

    def on_change(self, now):
        state = self.clock.state(now)
        if state != self.last:
            self.last = state
            self.pub.publish(String(data=format_bidding_state(*state)))
        # Wake up at the next phase change only (a one-shot timer on sim time).
        delay = max(self.clock.next_change(now) - now, 1e-3)
        self.ctx.timer(delay, self.on_change, oneshot=True)
