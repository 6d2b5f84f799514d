# The live view's marker publisher (swarm_main.nodes.visualizer; launch/scenario.launch view:=true,
# launch/replay.launch).
rate: 2.0   # MarkerArrays per sim second on /view/markers (RViz redraws on each)
