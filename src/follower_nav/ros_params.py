"""Reading a parameter dataclass from a ``get(name, default)`` function (rospy.get_param).

Every field is read under ``prefix`` (``~costmap/inflation_radius_m``); its type must
match the default's (an int is accepted for a float). A field declared with
``parameter(default, unit, rule)`` carries its unit and its range as data: read_dataclass
checks the rule (``Bounds`` or ``OneOf``), and the range's text is what the field's
``config/*.yaml`` comment must say (test_config_docs compares them), so the range a user
reads is the range the node enforces. Then the dataclass's own ``validate()``, when it
has one, checks what spans fields. Errors are ParamError naming the parameter and the
rule, so that a node can refuse to start with a clear message.
"""
import dataclasses
import math


class ParamError(ValueError):
    pass


def _number_text(x):
    return ('%g' % x) if isinstance(x, float) else str(x)


@dataclasses.dataclass(frozen=True)
class Bounds:
    """A numeric range written as the YAML comments write it: [10, 1000], (0, 200], > 0, >= 0."""
    low: float = None
    high: float = None
    low_open: bool = False
    high_open: bool = False

    def contains(self, value):
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def __str__(self):
        if self.low is not None and self.high is not None:
            return '%s%s, %s%s' % ('(' if self.low_open else '[', _number_text(self.low),
                                   _number_text(self.high), ')' if self.high_open else ']')
        if self.low is not None:
            return '%s %s' % ('>' if self.low_open else '>=', _number_text(self.low))
        if self.high is not None:
            return '%s %s' % ('<' if self.high_open else '<=', _number_text(self.high))
        return 'any'

    def rule(self):
        return ('in %s' % self) if self.low is not None and self.high is not None else str(self)


@dataclasses.dataclass(frozen=True)
class OneOf:
    """One of a few values: {32FC1, 16UC1}."""
    options: tuple

    def contains(self, value):
        return value in self.options

    def __str__(self):
        return '{%s}' % ', '.join(str(o) for o in self.options)

    def rule(self):
        return 'one of %s' % self


def parameter(default, unit='-', rule=None, doc_range=None):
    """A dataclass field with its unit and range as data.

    ``rule`` (Bounds or OneOf) is checked by read_dataclass; ``doc_range`` is the range's
    text when the rule spans fields (``> scan_range_min_m``, checked by ``validate()``) or
    is not a number (``path``). Without either: ``{true, false}`` for a bool, else ``any``.
    """
    if doc_range is None:
        doc_range = str(rule) if rule is not None else ('{true, false}' if isinstance(default, bool) else 'any')
    return dataclasses.field(default=default, metadata={'unit': unit, 'rule': rule, 'range': doc_range})


def documented(cls):
    """{field name: (unit, range text)} of the fields of ``cls`` declared with parameter()."""
    return {f.name: (f.metadata['unit'], f.metadata['range'])
            for f in dataclasses.fields(cls) if 'range' in f.metadata}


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
        given = get(name, default)
        value = _check_type(name, given, default)
        rule = f.metadata.get('rule')
        if rule is not None and not rule.contains(value):
            raise ParamError('parameter %s = %r must be %s' % (name, given, rule.rule()))
        values[f.name] = value
    instance = cls(**values)
    validate = getattr(instance, 'validate', None)
    try:
        if validate is not None:
            validate()
    except ValueError as exc:
        where = 'parameters %s*: ' % prefix if prefix.strip('~') else 'parameters: '
        raise ParamError(where + str(exc))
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
