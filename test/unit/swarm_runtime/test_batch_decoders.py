"""swarm_runtime.batch.decoders against genpy: the same message for every serialised one, and a
DeserializationError for a truncated one (the batch runtime delivers what they return)."""
import io

import genpy
import pytest
from geometry_msgs.msg import Point
from hypothesis import given, settings, strategies as st

from adaptive_autonomy.msg import IdStamp, IdStampArray, IdVal, IdValArray, StateRelay
from swarm_runtime.batch import decoders
from swarm_runtime.batch.core import decode

# derandomize: the same examples in every run (CI must not depend on the draw)
SETTINGS = settings(max_examples=200, deadline=None, derandomize=True)

names = st.text(max_size=12)     # any unicode, the empty string included
u32 = st.integers(0, 2 ** 32 - 6)    # room for canon() to carry nsecs into secs
nsecs = st.integers(0, 2 ** 32 - 1)   # above 1e9 too: canon() must move it the same way
floats = st.floats(allow_nan=False, width=64)


def times():
    return st.builds(_time, u32, nsecs)


def _time(secs, ns):
    t = genpy.Time()
    t.secs, t.nsecs = secs, ns      # not canonical on purpose: as a sender could write it
    return t


def serialise(msg):
    out = io.BytesIO()
    msg.serialize(out)
    return out.getvalue()


def same(decoded, reference):
    assert type(decoded) is type(reference)
    assert decoded == reference
    assert serialise(decoded) == serialise(reference)


idstamp_arrays = st.builds(
    lambda sender, stamp, data: IdStampArray(sender=sender, stamp=stamp,
                                             data=[IdStamp(id=i, stamp=t) for i, t in data]),
    names, times(), st.lists(st.tuples(names, times()), max_size=70))

idval_arrays = st.builds(
    lambda owner, data: IdValArray(id=owner, data=[IdVal(id=i, value=v) for i, v in data]),
    names, st.lists(st.tuples(names, st.floats(width=32)), max_size=70))

state_relays = st.builds(
    lambda sender, id_, stamp, battery, pos, dest, task: StateRelay(
        sender=sender, id=id_, stamp=stamp, battery=battery, pos=Point(*pos), destination=Point(*dest), task=task),
    names, names, times(), st.integers(-128, 127), st.tuples(floats, floats, floats),
    st.tuples(floats, floats, floats), st.integers(-2 ** 31, 2 ** 31 - 1))


@SETTINGS
@given(idstamp_arrays)
def test_idstamp_arrays_decode_as_genpy_decodes_them(msg):
    data = serialise(msg)
    same(decoders.idstamp_array(data), IdStampArray().deserialize(data))
    same(decode(IdStampArray, data), IdStampArray().deserialize(data))


@SETTINGS
@given(idval_arrays)
def test_idval_arrays_decode_as_genpy_decodes_them(msg):
    data = serialise(msg)
    reference = IdValArray().deserialize(data)
    decoded = decoders.idval_array(data)
    # NaN != NaN: compare what they serialise to and the ids, then the messages without NaNs
    assert serialise(decoded) == serialise(reference) and [e.id for e in decoded.data] == [e.id for e in reference.data]
    if not any(e.value != e.value for e in reference.data):
        same(decoded, reference)


@SETTINGS
@given(state_relays)
def test_state_relays_decode_as_genpy_decodes_them(msg):
    data = serialise(msg)
    same(decoders.state_relay(data), StateRelay().deserialize(data))


def test_the_top_level_stamp_is_made_canonical_as_genpy_makes_it():
    msg = IdStampArray(sender='robot1', stamp=_time(5, 2500000000), data=[IdStamp(id='BASE', stamp=_time(1, 1500000000))])
    decoded = decoders.idstamp_array(serialise(msg))
    assert (decoded.stamp.secs, decoded.stamp.nsecs) == (7, 500000000)
    assert (decoded.data[0].stamp.secs, decoded.data[0].stamp.nsecs) == (1, 1500000000)   # genpy leaves entries


@pytest.mark.parametrize('cls, msg', [
    (IdStampArray, IdStampArray(sender='robot1', data=[IdStamp(id='robot2'), IdStamp(id='BASE')])),
    (StateRelay, StateRelay(sender='robot1', id='robot2', task=3)),
    (IdValArray, IdValArray(id='robot1', data=[IdVal(id='robot2', value=0.5), IdVal(id='BASE', value=0.25)])),
])
def test_a_truncated_message_is_a_deserialization_error_as_in_genpy(cls, msg):
    data = serialise(msg)
    for cut in range(len(data)):
        with pytest.raises(genpy.DeserializationError):
            cls().deserialize(data[:cut])
        with pytest.raises(genpy.DeserializationError):
            decoders.DECODERS[cls](data[:cut])


def test_bad_utf8_is_replaced_as_genpy_replaces_it():
    data = serialise(StateRelay(sender='robot1', id='x', task=1)).replace(b'robot1', b'rob\xffot')   # same length
    same(decoders.state_relay(data), StateRelay().deserialize(data))
