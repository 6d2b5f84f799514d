"""Checks for arrays received from other agents (IdValArray, IdStampArray), which are untrusted.

Each check returns (ok, reason): reason is '' when ok, otherwise a short fixed string that a node
can count drops by (nodeutil.DropCounter) without echoing attacker-controlled text. The checks
never raise on bad content.
"""
import math

from swarm_runtime import checks

# Reasons, kept as constants so that nodes and tests agree on the spelling. The number reasons
# are swarm_runtime.checks's: a value or stamp must be a number there (not the string '1.5').
EMPTY_SENDER = 'empty sender'
UNKNOWN_SENDER = 'unknown sender'
TOO_MANY = 'too many entries'
EMPTY_ID = checks.EMPTY_ID
UNKNOWN_ID = 'unknown id'
DUPLICATE_ID = 'duplicate id'
NOT_A_NUMBER = checks.NOT_A_NUMBER
NON_FINITE = checks.NON_FINITE
NEGATIVE = checks.NEGATIVE
IN_FUTURE = 'stamp in the future'
_INF = math.inf


def _check_common(sender, pairs, known_agents, max_len):
    """Checks shared by both array kinds; returns a reason or ''."""
    if not checks.is_agent_id(sender):
        return EMPTY_SENDER
    if known_agents is not None and sender not in known_agents:
        return UNKNOWN_SENDER
    if len(pairs) > max_len:
        return TOO_MANY
    seen = set()
    for agent, _ in pairs:
        if not checks.is_agent_id(agent):
            return EMPTY_ID
        if known_agents is not None and agent not in known_agents:
            return UNKNOWN_ID
        if agent in seen:
            return DUPLICATE_ID
        seen.add(agent)
    return ''


def _number_reason(value):
    """'' for a finite number >= 0, else the reason it is not one."""
    if type(value) is float and 0.0 <= value < _INF:   # every value of a received message
        return ''
    return checks.reason_of(checks.nonnegative, value)


def validate_idvals(sender, pairs, known_agents=None, max_len=64):
    """Check an IdValArray from `sender` given as a list of (id, value) pairs.

    Rejects: empty sender; sender or any id not in `known_agents` (when given); more than
    `max_len` entries; empty or non-string id; duplicate id; value that is not a number, NaN,
    infinite or negative. An empty array is valid (an agent that trusts nobody).
    """
    reason = _check_common(sender, pairs, known_agents, max_len)
    if reason:
        return False, reason
    for _, value in pairs:
        reason = _number_reason(value)
        if reason:
            return False, reason
    return True, ''


def validate_stamps(sender, pairs, known_agents=None, max_len=64, now=None, max_future=60.0):
    """Check an IdStampArray from `sender` given as a list of (id, stamp seconds) pairs.

    Same id checks as validate_idvals; each stamp must be a finite number >= 0 and, when `now` is
    given, no more than `max_future` seconds ahead of it (a clock far ahead would make every
    relay look unnecessary).
    """
    reason = _check_common(sender, pairs, known_agents, max_len)
    if reason:
        return False, reason
    for _, stamp in pairs:
        reason = _number_reason(stamp)
        if reason:
            return False, reason
        if now is not None and stamp > float(now) + max_future:
            return False, IN_FUTURE
    return True, ''
