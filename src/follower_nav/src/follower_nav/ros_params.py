"""Reading a parameter dataclass from a ``get(name, default)`` function (rospy.get_param).

Every field is read under ``prefix`` (``~costmap/inflation_radius_m``); its type must
match the default's (an int is accepted for a float). A field declared with
``parameter(default, unit, rule)`` carries its unit and its range as data: read_dataclass
checks the rule (``Bounds``, ``OneOf``, ``NonEmpty`` or ``Each``), and the range's text is what the field's
``config/*.yaml`` comment must say (test_config_docs compares them), so the range a user
reads is the range the node enforces. Then the dataclass's own ``validate()``, when it
has one, checks what spans fields. A field declared with ``group(cls)`` is a nested
dataclass read under ``prefix + field + '/'`` (``~tracker/alpha``). Errors are ParamError naming the parameter and the
rule, so that a node can refuse to start with a clear message. ``read_config_strict`` reads a
node's whole loaded ``~`` mapping (or one group's) and also refuses a key the dataclass does
not declare (nodes/trajectory_predictor and the lockstep runner read its YAML so).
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


@dataclasses.dataclass(frozen=True)
class NonEmpty:
    """A string that is not empty (a topic, a frame, a file that must be given)."""

    def contains(self, value):
        return isinstance(value, str) and bool(value)

    def __str__(self):
        return 'non-empty'

    def rule(self):
        return 'a non-empty string'


def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


@dataclasses.dataclass(frozen=True)
class Each:
    """A list of ``length`` numbers, each within ``bounds``: [near, far] metres in [0, 2];
    ``or_empty``: the empty list too (a value not set yet)."""
    bounds: Bounds
    length: int
    or_empty: bool = False

    def contains(self, value):
        if self.or_empty and isinstance(value, (list, tuple)) and not value:
            return True
        return (isinstance(value, (list, tuple)) and len(value) == self.length
                and all(_is_number(x) and self.bounds.contains(x) for x in value))

    def __str__(self):
        return str(self.bounds)

    def rule(self):
        return '%s%d numbers, each %s' % ('[] or ' if self.or_empty else '', self.length, self.bounds.rule())


def parameter(default, unit='-', rule=None, doc_range=None):
    """A dataclass field with its unit and range as data.

    ``rule`` (Bounds or OneOf) is checked by read_dataclass; ``doc_range`` is the range's
    text when the rule spans fields (``> scan_range_min_m``, checked by ``validate()``) or
    is not a number (``path``). Without either: ``{true, false}`` for a bool, else ``any``.
    """
    if doc_range is None:
        doc_range = str(rule) if rule is not None else ('{true, false}' if isinstance(default, bool) else 'any')
    if isinstance(default, list):
        default = tuple(default)            # a dataclass default must not be mutable; a list is read as a tuple
    return dataclasses.field(default=default, metadata={'unit': unit, 'rule': rule, 'range': doc_range})


def group(cls):
    """A dataclass field holding the nested dataclass ``cls``, read under ``<field>/``."""
    return dataclasses.field(default_factory=cls, metadata={'group': cls})


def documented(cls, prefix=''):
    """{field name: (unit, range text)} of the fields of ``cls`` declared with parameter();
    a group's fields as ``group/field``."""
    out = {}
    for f in dataclasses.fields(cls):
        if 'group' in f.metadata:
            out.update(documented(f.metadata['group'], prefix + f.name + '/'))
        elif 'range' in f.metadata:
            out[prefix + f.name] = (f.metadata['unit'], f.metadata['range'])
    return out


def defaults(cls, prefix=''):
    """{field name: default} of ``cls``, a group's fields as ``group/field`` (what its YAML must hold)."""
    out = {}
    for f in dataclasses.fields(cls):
        if 'group' in f.metadata:
            out.update(defaults(f.metadata['group'], prefix + f.name + '/'))
        elif f.default is not dataclasses.MISSING:
            out[prefix + f.name] = f.default
        elif f.default_factory is not dataclasses.MISSING:
            out[prefix + f.name] = f.default_factory()
    return out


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
        value = tuple(value) if ok and isinstance(default, tuple) else value
    else:
        ok = True
    if not ok:
        raise ParamError('parameter %s = %r must be of type %s' % (name, value, type(default).__name__))
    return value


_MISSING = object()


def read_dataclass(cls, get, prefix='~', skip=(), required=False):
    """An instance of dataclass ``cls`` with each field from ``get(prefix + field, default)``;
    ``required``: a parameter not given is an error (no default is used silently)."""
    values = {}
    for f in dataclasses.fields(cls):
        if f.name in skip:
            continue
        if 'group' in f.metadata:
            values[f.name] = read_dataclass(f.metadata['group'], get, prefix + f.name + '/', required=required)
            continue
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = None
        name = prefix + f.name
        given = get(name, _MISSING if required else default)
        if given is _MISSING:
            raise ParamError('parameter %s is missing' % name)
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
    except ParamError:
        raise
    except ValueError as exc:
        where = 'parameters %s*: ' % prefix if prefix.strip('~') else 'parameters: '
        raise ParamError(where + str(exc))
    return instance


def check_fields(instance, prefix='~'):
    """Each field's type and rule, for a dataclass built in code rather than read (its
    ``validate()`` calls this): ParamError naming the first field that breaks its rule."""
    for f in dataclasses.fields(instance):
        value = getattr(instance, f.name)
        if 'group' in f.metadata:
            check_fields(value, prefix + f.name + '/')
            continue
        if 'range' not in f.metadata:
            continue
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        name = prefix + f.name
        checked = _check_type(name, value, default)
        rule = f.metadata['rule']
        if rule is not None and not rule.contains(checked):
            raise ParamError('parameter %s = %r must be %s' % (name, value, rule.rule()))


def read_config(cls, config, prefix='~', required=False):
    """``cls`` read from a loaded YAML mapping (dict_getter), as the node reads it from the server."""
    return read_dataclass(cls, dict_getter(config), prefix, required=required)


def unknown_keys(cls, config, prefix='~'):
    """The keys of a loaded mapping that ``cls`` does not declare (a group's as ``group/key``),
    sorted: a misspelt parameter would otherwise be ignored and its default used silently."""
    out = []
    declared = {f.name: f for f in dataclasses.fields(cls)}
    for key, value in (config or {}).items():
        f = declared.get(key)
        if f is None:
            out.append(prefix + str(key))
        elif 'group' in f.metadata and isinstance(value, dict):
            out += unknown_keys(f.metadata['group'], value, prefix + key + '/')
    return sorted(out)


def read_config_strict(cls, config, prefix='~', required=True):
    """``cls`` read from the loaded mapping ``config`` of the names under ``prefix`` (a node's
    whole ``~`` namespace, or one group's mapping under ``~group/``) as read_config reads it,
    a key ``cls`` does not declare refused: ParamError naming the parameters."""
    unknown = unknown_keys(cls, config, prefix)
    if unknown:
        raise ParamError('unknown parameter(s): %s' % ', '.join(unknown))
    inner = dict_getter(config)

    def get(name, default=None):
        return inner(name[len(prefix):], default)
    return read_dataclass(cls, get, prefix, required=required)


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
