"""mypagerank (thesis 5.2, 7.3.2, B.3.3): this agent's PageRank, the distributed Gauss-Seidel.

PR_self = (1 - d)/N + d * sum over received tables of their share for us, N = agents known.
A received table sums to its sender's PageRank, so every agent also knows the others' authority.

Subscribes: in/TrustTable (IdValArray, trust x PageRank from other agents; bad arrays are
  dropped and counted), out/TrustTable (our own, needed when we are dangling)
Publishes:  MyPagerank (std_msgs/Float32) and pageranks (IdValArray: every known agent's
  PageRank, ours included, for the authority check) at ~pagerank_rate
Parameters (config/trust.yaml): ~damping, ~pagerank_rate (Hz sim), ~table_timeout (s, 0 =
  never; a mode file may override it, config/options/field_timing.yaml), ~max_entries; agent_name
"""
from std_msgs.msg import Float32

from adaptive_autonomy.msg import IdValArray
from pagerank_trust.pagerank import DistributedPageRank
from pagerank_trust.validation import validate_idvals
from pagerank_trust.convert import idval_array_bytes, idval_pairs
from swarm_runtime.nodeutil import DropCounter, agent_set
from swarm_runtime.options import option


class MyPagerank(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        _, _, self.known = agent_set(ctx)
        self.max_entries = ctx.param('~max_entries', kind=int, low=1)
        timeout = option(ctx, 'table_timeout', low=0.0)
        self.rank = DistributedPageRank(self.agent, ctx.param('~damping', low=0.0, high=1.0, high_open=True),
                                        agents=sorted(self.known), table_timeout=timeout or None)
        self.drops = DropCounter(ctx)
        self.pub = ctx.publisher('MyPagerank', Float32, queue_size=1)
        self.all_pub = ctx.publisher('pageranks', IdValArray, queue_size=1)
        ctx.subscribe('in/TrustTable', IdValArray, self.on_table, queue_size=20)
        ctx.subscribe('out/TrustTable', IdValArray, self.on_table, queue_size=1)
        ctx.timer(1.0 / ctx.param('~pagerank_rate', low=0.0, low_open=True), self.on_timer)

    def on_table(self, msg):
        pairs = idval_pairs(msg)
        ok, reason = validate_idvals(msg.id, pairs, self.known, self.max_entries)
        if not ok:
            return self.drops.drop('TrustTable: ' + reason)
        self.rank.receive(msg.id, dict(pairs), self.ctx.now())

    def on_timer(self, now):
        pr = self.rank.update(now)
        self.pub.publish(Float32(data=pr))
        ranks = self.rank.known_pageranks()
        ranks[self.agent] = pr
        self.all_pub.publish_serialized(idval_array_bytes(self.agent, ranks))
