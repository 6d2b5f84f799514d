"""trusttimespagerank (thesis 7.3.2, B.3.4): what this agent contributes to everyone's PageRank.

On every trust table it publishes that table times its own PageRank on the channel, so that a
received table sums to its sender's PageRank. With no trust at all (dangling) it spreads its
PageRank evenly over every known agent, itself included, as centralised PageRank does.

Subscribes: TrustTable (IdValArray, normalised), MyPagerank (std_msgs/Float32)
Publishes:  out/TrustTable (IdValArray, id = this agent)
Parameters: agent_name; /agents or /robot_count (the agents known from the start)
"""
from std_msgs.msg import Float32

from adaptive_autonomy.msg import IdValArray
from pagerank_trust.pagerank import DistributedPageRank
from pagerank_trust.convert import idval_array_bytes, idval_pairs
from swarm_runtime.nodeutil import agent_set


class TrustTimesPagerank(object):
    def __init__(self, ctx):
        self.agent = ctx.raw_param('agent_name')
        base, robots, _ = agent_set(ctx)
        # Used only for outgoing(); the iteration itself runs in mypagerank.
        self.rank = DistributedPageRank(self.agent, agents=[base] + robots)
        self.own_pr = None
        self.pub = ctx.publisher('out/TrustTable', IdValArray, queue_size=1)
        ctx.subscribe('MyPagerank', Float32, self.on_pagerank, queue_size=1)
        ctx.subscribe('TrustTable', IdValArray, self.on_trust, queue_size=1)

    def on_pagerank(self, msg):
        self.own_pr = msg.data

    def on_trust(self, msg):
        shares = self.rank.outgoing(dict(idval_pairs(msg)), self.own_pr)
        self.pub.publish_serialized(idval_array_bytes(self.agent, shares))
