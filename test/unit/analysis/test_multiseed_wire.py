"""analysis.multiseed.wire_packet_table (issue 14): summary.md's packet table of both codecs from
`make wire`'s packets.json, next to the thesis's sizes, and a pointer when it is missing."""
import json
import os

from analysis import multiseed


def test_wire_table_lists_both_codecs_next_to_the_thesis(tmp_path):
    os.makedirs(str(tmp_path / 'wire'))
    sizes = {'state': {'ros': 80.0, 'ros+auth': 87.0, 'compact': 26.0, 'compact+auth': 32.0},
             'TrustTable': {'ros': 45.3, 'ros+auth': 51.3, 'compact': 6.4, 'compact+auth': 12.0}}
    (tmp_path / 'wire' / 'packets.json').write_text(json.dumps({'seed': 0, 'mean_bytes': sizes,
                                                                'goal': {'state': 40, 'TrustTable': 15}}))
    md = multiseed.wire_packet_table(str(tmp_path))
    state = [ln for ln in md.splitlines() if ln.startswith('| State [B]')][0]
    assert [c.strip() for c in state.split('|')[1:-1]] == ['State [B]', '83', '80', '87', '26', '32', '<= 40']
    trust = [ln for ln in md.splitlines() if ln.startswith('| Trust [B]')][0]
    assert '| 30 |' in trust and '12' in trust and '<= 15' in trust
    assert 'seed 0' in md


def test_wire_table_says_how_to_make_it_when_missing(tmp_path):
    assert 'make wire' in multiseed.wire_packet_table(str(tmp_path))
