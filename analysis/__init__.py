"""adaptive_autonomy analysis: a recorded rosbag -> figures, tables and a Markdown report.

* ``analysis.metrics``   ROS-free computations on plain data (series and table numbers)
* ``analysis.bagreader`` rosbag -> ``RunData`` (plain data), reindexing cut-off bags on a copy
* ``analysis.figures``   PNG figures (matplotlib Agg)
* ``analysis.report``    report.md and the Tests 1-4 summary
* ``analysis.pipeline``  the whole job for one bag or a folder of bags
* ``analysis.cli``       the ``analyse_bag`` command line

Only ``bagreader`` needs rosbag; the rest works on plain data.
"""
