# For the small mission (config/missions/small.yaml, Test 1): robot1 is lost at 15 s while it
# holds a task (test/integration/test_faults_batch.py and the fault_recovery rostest use the same).
faults:
  - {lose: robot1, at: 15}
