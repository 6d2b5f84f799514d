"""The command-line programs of the package (layer 4). Each ``<name>`` module has
``main(argv=None)`` returning the exit status, and ``<name> --help`` prints its usage and exits 0;
the executables (scripts/<name>, analysis/analyse_bag, analysis/summarise_seeds, nodes/batch) are
shims over them, installed by CMakeLists.txt:

- ``run_scenario``: the live scenario on a master of its own, with the verdict's exit status;
- ``experiment``: one test end to end (run, bag, analysis, report);
- ``sweep``: a sweep file (config/sweeps/*.yaml) on the local or a Dask engine (swarm_runtime.sweep);
- ``record_when_ready``: rosbag record, started once every node is ready;
- ``replay_play``: rosbag play of a bag without its own /clock.
"""
