"""Trust rewards from state synchronisation (thesis 7.3.1).

A received state is worth more the fresher it is (small dt_now) and the more it improves on what
was known before (large dt_old). Both time differences are squeezed into [0, 1) by
remap(dt) = dt / (dt + 1), so that an unknown prior (dt_old = inf) becomes 1, and the reward is the
plane

    reward = (1 - K) * dt_old - K * dt_now + K        (dt_* remapped)

whose corners give the thesis's fuzzy order for 0.5 < K < 1:

    1. dt_now small, dt_old large  -> 1
    2. dt_now small, dt_old small  -> K
    3. dt_now large, dt_old large  -> 1 - K
    4. dt_now large, dt_old small  -> 0

so every reward lies in [0, 1]. K is the gap in value between case 2 and case 3.
"""
import math

from swarm_runtime.params import check


def check_k(k):
    """Return K as a float, or raise ParamError (a ValueError) naming K unless 0.5 < K < 1.

    K <= 0.5 would rank a stale-but-new state (case 3) at or above a fresh duplicate (case 2), and
    K >= 1 would make case 3 worth nothing; the thesis excludes both.
    """
    return check('K', k, float, low=0.5, high=1.0, low_open=True, high_open=True)


def remap(dt):
    """Map a time difference dt >= 0 (seconds, inf allowed) to dt / (dt + 1) in [0, 1]; inf -> 1.

    Raises ValueError for NaN or negative dt; callers clamp negatives first because the clamp
    means something different for dt_now and dt_old.
    """
    dt = float(dt)
    if math.isnan(dt) or dt < 0.0:
        raise ValueError("remap: time difference must be >= 0, got %r" % dt)
    if math.isinf(dt):
        return 1.0
    return dt / (dt + 1.0)


def reward(dt_now, dt_old, k):
    """Reward in [0, 1] for a state of age `dt_now` that is `dt_old` newer than prior knowledge.

    Both arguments are raw seconds (not remapped). A negative dt_now (a stamp slightly in the
    future, e.g. clock skew) counts as 0 = perfectly fresh. dt_old <= 0 means the state is not
    newer than what was known, so it taught us nothing: it is scored as dt_old = 0. Use
    dt_old = inf when nothing was known before. NaN in either raises ValueError.
    """
    k = check_k(k)
    dt_now, dt_old = float(dt_now), float(dt_old)
    if math.isnan(dt_now) or math.isnan(dt_old):
        raise ValueError("reward: time differences must not be NaN (dt_now=%r, dt_old=%r)"
                         % (dt_now, dt_old))
    now_r = remap(max(dt_now, 0.0))
    old_r = remap(max(dt_old, 0.0))
    value = (1.0 - k) * old_r - k * now_r + k
    # The plane stays inside [0, 1] on the unit square; clamp only float round-off.
    return min(1.0, max(0.0, value))


def state_reward(new_stamp, known_stamp, now, k):
    """Reward for receiving a state stamped `new_stamp` at time `now`.

    `known_stamp` is the stamp of the state already held for the same agent, or None when nothing
    was known (then dt_old = inf). dt_now = now - new_stamp, dt_old = new_stamp - known_stamp.
    """
    dt_old = math.inf if known_stamp is None else float(new_stamp) - float(known_stamp)
    return reward(float(now) - float(new_stamp), dt_old, k)
