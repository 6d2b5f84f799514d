"""config/options/field_timing.yaml (and its improved variant): every key it sets reaches the node
that reads it, as a mode file (mode:=PATH, /scenario/improved), with the value the file gives; the
faithful mode keeps the config files' values; the improved variant is exactly the union of the
improved preset and the field timing, with the preset's timeouts scaled."""
import os

import pytest
import yaml

from unit.nodectx import make
from unit import REPO

FIELD = os.path.join(REPO, 'config', 'options', 'field_timing.yaml')
FIELD_IMPROVED = os.path.join(REPO, 'config', 'options', 'field_timing_improved.yaml')
IMPROVED = os.path.join(REPO, 'config', 'improved.yaml')
CYCLE = 150.0   # s: a TDMA cycle of 30 s slots, 4 AUVs + BASE


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def mode_params(path):
    """The parameters scenario.launch adds for mode:=PATH."""
    params = {'/scenario/mode': path, '/scenario/recovery': True}
    params.update({'/scenario/improved/' + k: v for k, v in load(path).items()})
    return params


def timing(params):
    """Every field-timing value as the nodes built with ``params`` hold it."""
    _, trust = make('trust', params=params)
    _, rank = make('mypagerank', params=params)
    _, sync = make('statemessagemanagement', params=params)
    _, clock = make('biddingstate', params=params)
    _, authority = make('authority', params=params)
    return {'external_contact_timeout': trust.table.contact_timeout,
            'RewardExpiration': trust.table.reward_expiration,
            'table_timeout': rank.rank.table_timeout,
            'stamps_timeout': sync.table.stamps_timeout,
            'relay_threshold': sync.table.relay_threshold,
            'bid_period': clock.clock.bid_period, 'auction_period': clock.clock.auction_period,
            'owner_timeout': authority.liveness.timeout,
            'contact_window': authority.liveness.contact_window,
            'contact_settle': authority.liveness.settle}


def test_field_timing_sets_every_timeout_it_names():
    field = load(FIELD)
    assert timing(mode_params(FIELD)) == field
    # whole cycles, or one slot (C / 5)
    assert all(v % CYCLE == 0 or v == CYCLE / 5 for v in field.values())


def test_faithful_mode_keeps_the_thesis_timeouts():
    assert timing({'/scenario/recovery': True}) == {
        'external_contact_timeout': 5.0, 'RewardExpiration': 30.0, 'table_timeout': 10.0,
        'stamps_timeout': 5.0, 'relay_threshold': 2.0, 'bid_period': 15.0, 'auction_period': 5.0,
        'owner_timeout': 90.0, 'contact_window': 45.0, 'contact_settle': 30.0}


def test_the_improved_variant_is_the_preset_with_field_timing_and_scaled_preset_timeouts():
    improved, field, both = load(IMPROVED), load(FIELD), load(FIELD_IMPROVED)
    scaled = {'contact_fade': 150.0, 'seed_plan': 300.0, 'seed_wait': 300.0}
    assert both == dict(improved, **field, **scaled)
    assert set(scaled) <= set(improved)
    assert timing(mode_params(FIELD_IMPROVED)) == field
    _, trust = make('trust', params=mode_params(FIELD_IMPROVED))
    assert trust.table.contact_fade == 150.0


@pytest.mark.parametrize('path', [FIELD, FIELD_IMPROVED])
def test_the_field_timing_files_are_modes_the_launch_accepts(path):
    from swarm_runtime import launch_args
    values, _ = launch_args.parse(['mode:=' + path])
    assert values['mode'] == path
