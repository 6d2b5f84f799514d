"""pagerank_trust: trust rewards, trust tables and PageRank (centralised and distributed).
Plain Python; the ROS wrappers live in nodes/."""
