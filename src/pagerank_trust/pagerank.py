"""PageRank over the swarm's trust graph, centralised and distributed (thesis 5, 5.2, 7.3.2,
B.3.3 mypagerank, B.3.4 trusttimespagerank).

The graph has an edge a -> b of weight trust[a][b] when agent a trusts agent b. Each row is
normalised into transition probabilities, and

    PR(i) = (1 - d) / N + d * sum_j PR(j) * P(j -> i)

An agent with no outgoing trust (dangling) is treated as linking to every node, itself included,
with probability 1/N: the networkx convention, which keeps the ranks summing to 1.

`pagerank` is the centralised reference (equal to networkx.pagerank). `DistributedPageRank` is one
agent's share of the thesis's distributed iteration: each agent broadcasts its normalised trust
scaled by its own PageRank (trusttimespagerank) and recomputes its own PageRank from what the others
broadcast (mypagerank).
"""
import numpy as np

from swarm_runtime import checks
from swarm_runtime.params import check


def _check_d(d):
    # d = 1 removes the random restart and the iteration need not converge.
    return check('d', d, float, low=0.0, high=1.0, high_open=True)


def _check_weight(owner, other, weight):
    if not checks.is_finite(weight) or weight < 0.0:
        raise ValueError("trust %r -> %r must be finite and >= 0, got %r" % (owner, other, weight))
    return float(weight)


def pagerank(trust, d=0.85, tol=1e-12, max_iter=10000):
    """PageRank {agent: rank} of the trust graph `trust` = {agent: {other: weight >= 0}}.

    Every agent named anywhere (as a key or inside a row) is a node. Rows are normalised; a row
    that is empty or all zero makes its agent dangling (spreads its rank over all nodes). Ranks
    sum to 1. Stops as networkx does, when the L1 change of one step is below N * tol; raises
    RuntimeError after max_iter steps. ValueError for negative or non-finite weights, ParamError
    unless 0 <= d < 1. Agrees with networkx.pagerank(G, alpha=d, weight='weight', tol=tol).
    """
    d = _check_d(d)
    nodes = sorted(set(trust) | {other for row in trust.values() for other in row})
    n = len(nodes)
    if n == 0:
        return {}
    index = {agent: i for i, agent in enumerate(nodes)}
    weights = np.zeros((n, n))
    for owner, row in trust.items():
        for other, weight in row.items():
            weights[index[owner], index[other]] += _check_weight(owner, other, weight)
    out_weight = weights.sum(axis=1)
    dangling = out_weight == 0.0
    transition = np.divide(weights, out_weight[:, None], out=np.zeros_like(weights),
                           where=~dangling[:, None])
    ranks = np.full(n, 1.0 / n)
    for _ in range(max_iter):
        previous = ranks
        ranks = d * (previous @ transition + previous[dangling].sum() / n) + (1.0 - d) / n
        if np.abs(ranks - previous).sum() < n * tol:
            return {agent: float(ranks[index[agent]]) for agent in nodes}
    raise RuntimeError("pagerank did not converge in %d iterations" % max_iter)


def normalise(table):
    """Return {agent: weight / total} for weights > 0; {} if nothing is positive.

    ValueError for negative or non-finite weights.
    """
    positive = {a: w for a, w in ((a, _check_weight('table', a, w)) for a, w in table.items())
                if w > 0.0}
    total = sum(positive.values())
    return {a: w / total for a, w in positive.items()} if total > 0.0 else {}


class DistributedPageRank:
    """One agent's part of the distributed PageRank iteration (thesis 5.2, 7.3.2).

    Protocol, repeated continuously by every agent:
      1. publish `outgoing(normalised_trust)` on out/TrustTable (trusttimespagerank) and pass
         it to our own `receive(self_id, ...)`;
      2. `receive(sender, table, now)` every table heard on in/TrustTable;
      3. `update(now)` recomputes our own PageRank (mypagerank).
    With every table from every agent this is the Jacobi/Gauss-Seidel iteration of `pagerank`
    and converges to the same ranks.

    self_id: this agent. d: damping, 0 <= d < 1.
    agents: optional roster of agents known from the start (counted in N even before they are
        heard of).
    table_timeout: optional seconds after which a sender's table is forgotten (it left range);
        None (default) keeps tables forever.
    """

    def __init__(self, self_id, d=0.85, agents=(), table_timeout=None):
        if not isinstance(self_id, str) or not self_id:
            raise ValueError("self_id must be a non-empty string, got %r" % (self_id,))
        self.self_id = self_id
        self.d = _check_d(d)
        self.table_timeout = (None if table_timeout is None else
                              check('table_timeout', table_timeout, float, low=0.0))
        self._roster = set(agents) | {self_id}
        self._tables = {}  # sender -> (now received, {agent: share of sender's PageRank}, their sum)
        # How many of the kept tables name each agent, as sender or entry: known_agents without
        # a pass over every table (N tables of N entries in an N-agent swarm, on every update).
        self._mentions = {}
        self._pagerank = None

    def known_agents(self):
        """Every agent we know of: roster, self, senders, and everyone named in any table."""
        return self._roster.union(self._mentions)

    def _count(self, sender, table, step):
        mentions = self._mentions
        for agent in (sender, *table):
            n = mentions.get(agent, 0) + step
            if n:
                mentions[agent] = n
            else:
                del mentions[agent]

    @property
    def pagerank(self):
        """Our current PageRank estimate; 1/N before the first update."""
        if self._pagerank is None:
            return 1.0 / len(self.known_agents())
        return self._pagerank

    def outgoing(self, trust_table, own_pr=None):
        """{agent: share} to publish: our normalised trust times our PageRank `own_pr` (default:
        the current estimate). With no trust at all we are dangling and give own_pr / N to every
        known agent, ourselves included, as networkx does. The shares sum to own_pr.

        `trust_table` is re-normalised here because it may have passed through float32 messages.
        """
        own_pr = self.pagerank if own_pr is None else float(own_pr)
        trust = normalise({a: w for a, w in trust_table.items() if a != self.self_id})
        if not trust:
            known = self.known_agents() | set(trust_table)
            return {agent: own_pr / len(known) for agent in sorted(known)}
        return {agent: w * own_pr for agent, w in trust.items()}

    def receive(self, sender, table, now):
        """Keep `sender`'s latest published table {agent: share}, received at `now`.

        Our own table is passed in here too. ValueError for negative or non-finite shares.
        """
        checked = {agent: _check_weight(sender, agent, share) for agent, share in table.items()}
        old = self._tables.get(sender)
        if old is not None:
            self._count(sender, old[1], -1)
        self._count(sender, checked, 1)
        self._tables[sender] = (float(now), checked, float(sum(checked.values())))

    def forget_stale(self, now):
        """Drop tables older than table_timeout (no-op when it is None)."""
        if self.table_timeout is None:
            return
        for sender, (received, table, _) in list(self._tables.items()):
            if float(now) - received > self.table_timeout:
                del self._tables[sender]
                self._count(sender, table, -1)

    def update(self, now):
        """Recompute and return our PageRank: (1 - d)/N + d * sum over tables of their share
        for us, N = number of known agents."""
        self.forget_stale(now)
        n = len(self.known_agents())
        incoming = sum(table.get(self.self_id, 0.0) for _, table, _ in self._tables.values())
        self._pagerank = (1.0 - self.d) / n + self.d * incoming
        return self._pagerank

    def known_pageranks(self):
        """{sender: its PageRank} as implied by its last table (a table sums to its sender's
        PageRank). Used by the authority check."""
        return {sender: total for sender, (_, _, total) in self._tables.items()}
