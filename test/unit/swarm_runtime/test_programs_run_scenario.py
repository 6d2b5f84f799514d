"""run_scenario's checks before a live launch (swarm_runtime.programs.run_scenario)."""
import os

from swarm_runtime.programs.run_scenario import live_allocation
from unit import REPO


def test_a_cbba_mode_is_refused_live_with_one_line():
    mode = os.path.join(REPO, 'config', 'options', 'cbba.yaml')
    assert live_allocation({'mode': mode}) == (
        'mode:=%s: allocation cbba runs on the batch runtime only (rosrun adaptive_autonomy batch ...)' % mode)


def test_the_thesis_auction_modes_pass():
    assert live_allocation({'mode': 'faithful'}) == ''
    assert live_allocation({'mode': 'improved'}) == ''
    assert live_allocation({'mode': os.path.join(REPO, 'config', 'options', 'release.yaml')}) == ''
