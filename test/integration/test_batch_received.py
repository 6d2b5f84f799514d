"""No node modifies a message it received: the batch runtime shares one deserialised message
among its subscribers (and, with Bus.RECEIVED_CACHE, among repeats of the same bytes), so a node
changing one would change what others hear. Whole scenarios run with the check on
(``check_received``: each received message must still serialise to the bytes it came as)."""
import os

import pytest

from swarm_runtime.batch.cli import scenario_values
from swarm_runtime.batch.runner import BatchRun

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


@pytest.mark.parametrize('argv', [
    ['channel:=test2', 'seed:=0', 'time_limit:=3000', 'duration:=0'],           # to the verdict
    ['channel:=test4', 'seed:=3', 'mode:=improved', 'duration:=300',
     'faults:=%s' % os.path.join(REPO, 'config', 'faults', 'lose_robot2.yaml')],
    ['channel:=test3', 'seed:=1', 'codec:=compact', 'auth:=true', 'duration:=200',
     'faults:=%s' % os.path.join(REPO, 'config', 'faults', 'intruder.yaml')],
], ids=['test2-faithful', 'test4-improved-faults', 'test3-compact-auth-intruder'])
def test_no_node_modifies_a_message_it_received(argv, monkeypatch):
    from swarm_runtime.batch.core import Bus
    monkeypatch.setattr(Bus, 'RECEIVED_CACHE', 4096)   # repeats shared too: a kept message is checked again
    run = BatchRun(scenario_values(argv), screen=open(os.devnull, 'w'), check_received=True)
    assert run.run() in (0, 1)      # 3 would be a MutatedMessage (or another node error)
    assert run.scheduler.now > 0 and run.bus.received
