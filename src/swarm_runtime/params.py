"""Start-up parameter checks shared by every node.

A bad value must stop the node with one line naming the parameter and the value. `ParamError`
carries that line; `swarm_runtime.ros_runtime.main` prints it and exits non-zero. The checks take a plain
getter so they are testable without ROS.
"""
import math


class ParamError(ValueError):
    """A parameter is missing or out of range. str(err) is the one-line message."""


_MISSING = object()


def check(name, value, kind=float, low=None, high=None, low_open=False, high_open=False,
          allow_inf=False, choices=None):
    """Return `value` converted to `kind`, or raise ParamError naming `name` and `value`."""
    try:
        if kind is bool:
            if not isinstance(value, bool):
                raise TypeError
            v = value
        elif kind is float:
            if isinstance(value, bool):
                raise TypeError
            v = float(value)
            if math.isnan(v) or (math.isinf(v) and not allow_inf):
                raise ValueError
        elif kind is int:
            if isinstance(value, bool) or float(value) != int(value):
                raise TypeError
            v = int(value)
        else:
            v = kind(value)
    except (TypeError, ValueError, OverflowError):
        raise ParamError("parameter %s: invalid value %r (expected %s)" % (name, value, kind.__name__))
    if choices is not None and v not in choices:
        raise ParamError("parameter %s: invalid value %r (expected one of %s)" % (name, value, list(choices)))
    if low is not None and (v < low or (low_open and v == low)):
        raise ParamError("parameter %s: invalid value %r (must be %s %s)" % (name, value, '>' if low_open else '>=', low))
    if high is not None and (v > high or (high_open and v == high)):
        raise ParamError("parameter %s: invalid value %r (must be %s %s)" % (name, value, '<' if high_open else '<=', high))
    return v


def get(getter, name, default=_MISSING, **kw):
    """Read parameter `name` with `getter(name, default)` (rospy.get_param) and check it."""
    value = getter(name, None if default is _MISSING else default)
    if value is None:
        raise ParamError("parameter %s: missing (no default in config/)" % name)
    return check(name, value, **kw)


def parse_limit(name, value):
    """Channel limits may be 'inf' / .inf in YAML for 'unlimited' (Test 1)."""
    if isinstance(value, str) and value.strip().lower() in ('inf', '.inf', 'infinity', 'unlimited'):
        return math.inf
    return check(name, value, float, low=0.0, allow_inf=True)
