"""pagerank_trust's node classes through FakeContext."""
import pytest
from std_msgs.msg import Float32

from adaptive_autonomy.msg import IdVal
from pagerank_trust.convert import idval_array
from unit.nodectx import make


def test_mypagerank_publishes_its_pagerank_on_its_timer():
    ctx, node = make('mypagerank')
    ctx.advance(0.5)
    assert ctx.published('MyPagerank') == []
    # Every other agent sends robot1 its share: BASE 0.2, robot2 0.1, robot3 0.1.
    for sender, share in (('BASE', 0.2), ('robot2', 0.1), ('robot3', 0.1)):
        ctx.deliver('in/TrustTable', idval_array(sender, {'robot1': share}))
    ctx.advance(0.5)
    pr = ctx.published('MyPagerank')[-1].data
    assert pr == pytest.approx((1 - 0.85) / 4 + 0.85 * 0.4, rel=1e-6)
    ranks = ctx.published('pageranks')[-1]
    assert ranks.id == 'robot1' and [e.id for e in ranks.data] == ['BASE', 'robot1', 'robot2', 'robot3']
    assert dict((e.id, e.value) for e in ranks.data)['BASE'] == pytest.approx(0.2, rel=1e-6)


def test_mypagerank_drops_bad_tables_and_forgets_old_ones():
    ctx, node = make('mypagerank')
    bad = idval_array('robot2', {'robot1': 0.5})
    bad.data.append(IdVal(id='robot1', value=0.1))                        # duplicate id
    ctx.deliver('in/TrustTable', bad)
    ctx.deliver('in/TrustTable', idval_array('robot9', {'robot1': 0.5}))  # unknown sender
    assert node.drops.total == 2
    ctx.deliver('in/TrustTable', idval_array('robot2', {'robot1': 0.5}))
    ctx.advance(1.0)
    with_table = ctx.published('MyPagerank')[-1].data
    ctx.advance(12.0)                                                   # table_timeout 10 s
    assert ctx.published('MyPagerank')[-1].data < with_table


def test_trust_table_is_normalised_and_includes_base():
    ctx, node = make('trust')
    ctx.deliver('in/TrustTable', idval_array('robot2', {}))              # contact with robot2
    ctx.deliver('reward', IdVal(id='robot2', value=1.0))
    ctx.deliver('reward', IdVal(id='robot9', value=1.0))                 # unknown: dropped
    ctx.advance(2.0)
    table = {e.id: e.value for e in ctx.published('TrustTable')[-1].data}
    assert sum(table.values()) == pytest.approx(1.0)
    assert table['BASE'] > 0 and table['robot2'] > 0 and node.drops.total == 1


def test_trusttimespagerank_scales_the_table_by_own_pagerank():
    ctx, _ = make('trusttimespagerank')
    ctx.deliver('MyPagerank', Float32(data=0.4))
    ctx.deliver('TrustTable', idval_array('robot1', {'BASE': 0.75, 'robot2': 0.25}))
    out = ctx.published('out/TrustTable')[-1]
    assert out.id == 'robot1'
    assert {e.id: e.value for e in out.data} == {'BASE': pytest.approx(0.3), 'robot2': pytest.approx(0.1)}
