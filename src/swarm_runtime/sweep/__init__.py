"""Seed sweeps: one file (config/sweeps/*.yaml, docs/sweeps.md) names tests, seeds and a grid of
points; every (point, test, seed) is one task that runs in a process of its own on an engine.

- ``spec``: the sweep file and the command line's overrides -> the tasks (checked: a bad key is
  one line, SweepError);
- ``seed``: ``run_seed(task) -> result`` (the batch runner and the bag analysis of one seed, in
  a scratch folder, the files returned as bytes) and ``run_isolated`` (the same in a process of
  its own, forked by a seed server that has imported the package once, with a pinned hash seed
  and a wall limit: what the engines run);
- ``engines``: local (worker threads that each drive one seed process) and dask (Dask
  distributed: a cluster given by its scheduler address, or a local one);
- ``store``: OUT's lock, the configuration hash, atomic seed folders, resume;
- ``summary``: OUT/summary.md and summary.json, and the experiments' own tables;
- ``driver``: the sweep from tasks to folders, progress and exit status.
"""
