"""Reading a parameter dataclass from a ``get(name, default)`` function (rospy.get_param).

Every field is read under ``prefix`` (``~costmap/inflation_radius_m``); its type must
match the default's (an int is accepted for a float); then the dataclass's own
``validate()`` checks ranges. Errors are ParamError naming the parameter, so that a
node can refuse to start with a clear message.
"""
import dataclasses
import math


class ParamError(ValueError):
    pass


def _check_type(name, value, default):
    if isinstance(default, bool):
        ok = isinstance(value, bool)
    elif isinstance(default, float):
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        value = float(value) if ok else value
    elif isinstance(default, int):
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif isinstance(default, str):
        ok = isinstance(value, str)
    elif isinstance(default, (list, tuple)):
        ok = isinstance(value, (list, tuple))
    else:
        ok = True
    if not ok:
        raise ParamError('parameter %s = %r must be of type %s' % (name, value, type(default).__name__))
    return value


def read_dataclass(cls, get, prefix='~', skip=()):
    """An instance of dataclass ``cls`` with each field from ``get(prefix + field, default)``."""
    values = {}
    for f in dataclasses.fields(cls):
        if f.name in skip:
            continue
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = None
        name = prefix + f.name
        values[f.name] = _check_type(name, get(name, default), default)
    instance = cls(**values)
    try:
        instance.validate()
    except ValueError as exc:
        raise ParamError('parameters %s*: %s' % (prefix, exc))
    return instance


def read_value(get, name, default, check, meaning):
    """One parameter checked by ``check``; ParamError(meaning) when it fails."""
    value = get(name, default)
    try:
        value = _check_type(name, value, default)
        ok = check(value)
    except ParamError:
        raise
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ParamError('parameter %s = %r is invalid: %s' % (name, value, meaning))
    return value


def dict_getter(config):
    """A rospy.get_param-like ``get(name, default)`` over a loaded YAML mapping
    (``'~a/b'`` -> ``config['a']['b']``), so that cores are built from config/*.yaml
    without a master exactly as the nodes build them."""
    def get(name, default=None):
        node = config or {}
        *groups, key = name.lstrip('~').split('/')
        for group in groups:
            node = node.get(group) or {}
        return node.get(key, default)
    return get
