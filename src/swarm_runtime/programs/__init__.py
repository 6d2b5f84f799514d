"""The command-line programs of the package (layer 4). Each ``<name>`` module has
``main(argv=None)`` returning the exit status, and ``<name> --help`` prints its usage and exits 0;
the executables (scripts/<name>, analysis/analyse_bag, analysis/summarise_seeds, nodes/batch) are
shims over them, installed by CMakeLists.txt:

- ``run_scenario``: the live scenario on a master of its own, with the verdict's exit status;
- ``experiment``: one test end to end (run, bag, analysis, report);
- ``faults_table``: faithful vs recovery under the fault files of config/faults/;
- ``improved_table``: the faithful mode, each improved-mode option and the preset, Tests 1-4;
- ``record_when_ready``: rosbag record, started once every node is ready;
- ``replay_play``: rosbag play of a bag without its own /clock.
"""
