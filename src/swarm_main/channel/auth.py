"""Authenticated frames: a sequence number and a truncated HMAC-SHA256 tag per frame.

Frame::

    hdr(1) seq(2) body tag(4)

``hdr`` is swarm_main.channel.codec's type code and sender (transmitter) index; ``seq`` the low 16 bits
of the transmitter's frame counter (one counter per transmitter, all topics, starting at 1);
``tag`` the first TAG_BYTES bytes of HMAC-SHA256(key of the transmitter, DOMAIN || full
counter (8 bytes) || hdr || seq || body). The full counter is never sent: a receiver takes the
value with these low 16 bits closest to the last counter it accepted from that transmitter (as
SRTP does with its rollover counter), so a frame replayed after 65536 more frames fails its
tag (``bad_tag``). A receiver that misses 32768 frames in a row of one transmitter loses step
with it (its frames then fail as ``bad_tag``); at ~5 frames/s that is a silence of ~2 h.

A receiver (``Receiver``, one per agent) knows every roster member's key and drops, with a fixed
reason: ``unknown_sender`` (a sender index outside the roster), ``bad_tag`` (the tag does not
match: forged, altered, or from a transmitter without the key), ``replay`` (a counter already
accepted, or more than WINDOW below the highest accepted one: a replayed frame). The window (as
IPsec's anti-replay window) is there because the channel model can deliver a frame a few ms
before the one sent just before it on the same link: the propagation delay is taken at the
distance when each starts, and a frame sent inside min_dist right after one sent further out
overtakes it. In Test 2 runs (with the intruder) a strict "above the last" rule dropped 237-312
genuine frames per run as replays, this window 0-21.

Cost: 6 bytes per frame (seq 2 + tag 4), 48 ms of airtime at 1 kbit/s. A 4-byte tag gives a
forger a 2**-32 chance per attempt.

Keys: 32 bytes per agent, from a key file (yaml mapping agent -> 64 hex digits) named in the
launch (``keys:=``), never in config defaults; without one, ``derive_keys(seed, roster)`` derives
them from the scenario seed (fine for a simulation, not for a real swarm: anyone who knows the
seed knows the keys) and globalsync writes them to ``keys.yaml`` next to the bag (the run's
output folder), logging where once.
"""
import hashlib
import hmac
import os

import yaml

from swarm_main.channel.codec import Rejected

TAG_BYTES = 4
SEQ_BYTES = 2
OVERHEAD = SEQ_BYTES + TAG_BYTES
WINDOW = 16   # frames: a counter up to this far below the highest accepted one may still come
DOMAIN = b'adaptive_autonomy/frame/v1'

BAD_TAG = 'bad_tag'
UNKNOWN_SENDER = 'unknown_sender'
REPLAY = 'replay'
REASONS = (BAD_TAG, UNKNOWN_SENDER, REPLAY)


def derive_keys(seed, roster):
    """{agent: 32-byte key} derived from the scenario seed (simulation only)."""
    return {a: hashlib.sha256(b'%s/key/%d/%s' % (DOMAIN, int(seed), a.encode())).digest() for a in roster}


def load_keys(path, roster):
    """{agent: key} from a yaml key file; ValueError naming the problem."""
    with open(path) as f:
        data = yaml.safe_load(f)
    if not isinstance(data, dict):
        raise ValueError('key file %s: expected a mapping agent -> hex key' % path)
    keys = {}
    for agent in roster:
        text = data.get(agent)
        try:
            key = bytes.fromhex(str(text))
        except ValueError:
            key = b''
        if len(key) < 16:
            raise ValueError('key file %s: no key of >= 16 bytes (hex) for %s' % (path, agent))
        keys[agent] = key
    return keys


def write_keys(path, keys):
    """Write {agent: key} as a yaml key file readable only by its owner."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, 'w') as f:
        f.write('# per-agent frame keys, derived from the seed: for this simulation only\n')
        yaml.safe_dump({a: k.hex() for a, k in sorted(keys.items())}, f, default_flow_style=False)


def tag(key, counter, signed):
    return hmac.new(key, DOMAIN + counter.to_bytes(8, 'big') + signed, hashlib.sha256).digest()[:TAG_BYTES]


class Sender(object):
    """One transmitter's frame counter and key: ``seal(hdr, body)`` -> the frame."""

    def __init__(self, key):
        self.key = key
        self.counter = 0

    def seal(self, hdr, body):
        self.counter += 1
        signed = hdr + (self.counter & 0xFFFF).to_bytes(SEQ_BYTES, 'big') + body
        return signed + tag(self.key, self.counter, signed)


class Receiver(object):
    """One agent's view of every roster transmitter: keys and the last counter accepted."""

    def __init__(self, keys_by_index, own=None, own_sender=None):
        """own: this agent's index; own_sender: its Sender. A frame in its own name is its own
        frame played back to it (``replay``) or a forgery (``bad_tag``): never accepted."""
        self.keys = dict(keys_by_index)   # sender index -> key
        self.last = {}                    # sender index -> highest accepted full counter
        self.seen = {}                    # sender index -> bit i set: counter last - i accepted
        self.own, self.own_sender = own, own_sender

    def open(self, frame, sender_index):
        """(seq counter, body offset, body end) of an authentic fresh frame; Rejected(reason)."""
        key = self.keys.get(sender_index)
        if key is None:
            raise Rejected(UNKNOWN_SENDER)
        if len(frame) < 1 + OVERHEAD:
            raise Rejected(BAD_TAG, 'frame too short')
        low = int.from_bytes(frame[1:1 + SEQ_BYTES], 'big')
        mine = sender_index == self.own and self.own_sender is not None
        last = self.own_sender.counter if mine else self.last.get(sender_index, 0)
        # The counter with these low bits closest to last + 1.
        counter = (last + 1) - (((last + 1) - low + 0x8000) % 0x10000 - 0x8000)
        end = len(frame) - TAG_BYTES
        if counter < 1 or not hmac.compare_digest(tag(key, counter, frame[:end]), frame[end:]):
            raise Rejected(BAD_TAG)
        if mine:
            raise Rejected(REPLAY, 'own frame')
        seen = self.seen.get(sender_index, 0)
        if counter > last:
            self.seen[sender_index] = ((seen << (counter - last)) | 1) & ((1 << WINDOW) - 1)
            self.last[sender_index] = counter
        elif last - counter >= WINDOW or seen >> (last - counter) & 1:
            raise Rejected(REPLAY)
        else:
            self.seen[sender_index] = seen | 1 << (last - counter)
        return counter, 1 + SEQ_BYTES, end
