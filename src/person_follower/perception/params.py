"""Start-up parameter checking for the perception nodes, without rospy.

``read_params(get, specs)`` calls ``get(name, default)`` (``rospy.get_param`` with a
``~`` prefix in a node) for every spec and returns a dict, or raises
``ParameterError`` naming the first parameter that is missing or out of range.
"""
import math
from dataclasses import dataclass


class ParameterError(ValueError):
    pass


@dataclass
class Spec:
    name: str
    default: object
    check: object        # value -> bool
    meaning: str         # what a valid value is, for the error message


def number(lo=None, hi=None, lo_open=False, hi_open=False, integer=False):
    def check(value):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return False
        if integer and not isinstance(value, int):
            return False
        if not math.isfinite(value):
            return False
        if lo is not None and (value <= lo if lo_open else value < lo):
            return False
        if hi is not None and (value >= hi if hi_open else value > hi):
            return False
        return True
    return check


def one_of(*choices):
    return lambda value: value in choices


def boolean(value):
    return isinstance(value, bool)


def string(value):
    return isinstance(value, str)


def non_empty_string(value):
    return isinstance(value, str) and bool(value)


def number_list(length, lo=None, hi=None):
    element = number(lo, hi)

    def check(value):
        return isinstance(value, (list, tuple)) and len(value) == length and all(map(element, value))
    return check


def read_params(get, specs):
    values = {}
    for spec in specs:
        value = get(spec.name, spec.default)
        if isinstance(value, int) and not isinstance(value, bool) and isinstance(spec.default, float):
            value = float(value)  # 1 in YAML for a float parameter
        if not spec.check(value):
            raise ParameterError('parameter ~%s = %r is invalid: %s' % (spec.name, value, spec.meaning))
        values[spec.name] = value
    return values
