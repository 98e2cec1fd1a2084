"""One owner of /cmd_vel at a time: a velocity multiplexer in the spirit of twist_mux.

Each *input* is a velocity source with a priority and a timeout: it holds the base
while its latest command is younger than the timeout and no input of higher
priority holds it. Each *lock* is a stop switch with a priority: while engaged
(true, and refreshed within its timeout when it has one) no input of lower
priority may drive and the output is zero. Unlike twist_mux, a lock or a source
that goes silent is followed by zero commands at once, not by the base's own
timeout, so that the robot never keeps the last command of a source that let go.
A source known to be gone (the node shell sees every publisher of its topic disconnect:
the process died) is released at once, without waiting for its timeout.

    mux = VelocityMux([MuxInput('teleop', 100, 0.5), MuxInput('follower', 50, 0.25)],
                      [MuxLock('safety_stop', 255, 0.0)])
    mux.command('follower', now_s, v, w)     # -> (v, w) to publish now, or None
    mux.set_lock('safety_stop', now_s, True)
    mux.tick(now_s)                          # -> (v, w) to publish now, or None
    mux.release('follower', now_s)           # the source is gone: -> (v, w) to publish now, or None
    mux.owner(now_s)                         # name of the input or lock holding the base ('' = none)
"""
import math
from dataclasses import dataclass
from typing import Dict, Optional, Sequence, Tuple

from follower_nav.ros_params import Bounds, NonEmpty, ParamError, dict_getter, parameter, read_dataclass

FUTURE_TOLERANCE_S = 0.05   # clock noise; a command older than the clock by more is from before a jump back


@dataclass(frozen=True)
class MuxInput:
    name: str
    priority: int
    timeout_s: float


@dataclass(frozen=True)
class MuxLock:
    name: str
    priority: int
    timeout_s: float = 0.0      # 0: engaged until released (no refresh needed)


class VelocityMux:
    """Chooses, among inputs and locks, who drives; see the module docstring."""

    def __init__(self, inputs: Sequence[MuxInput], locks: Sequence[MuxLock] = ()):
        names = [i.name for i in inputs] + [lock.name for lock in locks]
        if not inputs:
            raise ValueError('at least one input is needed')
        if len(set(names)) != len(names):
            raise ValueError('input and lock names must be unique: %s' % ', '.join(names))
        for item in list(inputs) + list(locks):
            if not item.name:
                raise ValueError('an input or lock needs a name')
            if not (isinstance(item.priority, int) and 0 <= item.priority <= 255):
                raise ValueError('%s: priority must be an integer in [0, 255]' % item.name)
            if not (math.isfinite(item.timeout_s) and item.timeout_s >= 0.0):
                raise ValueError('%s: timeout_s must be >= 0' % item.name)
            if isinstance(item, MuxInput) and item.timeout_s <= 0.0:
                raise ValueError('%s: an input needs timeout_s > 0' % item.name)
        priorities = [i.priority for i in inputs]
        if len(set(priorities)) != len(priorities):
            raise ValueError('input priorities must differ (who drives would be ambiguous)')
        self.inputs: Dict[str, MuxInput] = {i.name: i for i in inputs}
        self.locks: Dict[str, MuxLock] = {lock.name: lock for lock in locks}
        self._last: Dict[str, Tuple[float, float, float]] = {}     # input -> (stamp, v, w)
        self._lock_state: Dict[str, Tuple[float, bool]] = {}       # lock -> (stamp, engaged)
        self._owner = ''          # who held the base at the last decision

    # -- inputs ----------------------------------------------------------------------
    def command(self, name: str, now_s: float, v_mps: float, w_radps: float) -> Optional[Tuple[float, float]]:
        """A command from input ``name``; returns what to publish now (see ``tick``): the
        command itself when ``name`` holds the base. A non-finite command counts as none
        (the input is not refreshed by it)."""
        if name not in self.inputs:
            raise KeyError('unknown input %r' % name)
        if math.isfinite(v_mps) and math.isfinite(w_radps):
            self._last[name] = (float(now_s), float(v_mps), float(w_radps))
        return self._decide(now_s, name)

    def release(self, name: str, now_s: float) -> Optional[Tuple[float, float]]:
        """Input ``name`` is gone (its publishers disconnected): its latest command no longer
        holds the base, whatever its timeout; returns what to publish now (see ``tick``): zero
        when it held the base and nobody takes over."""
        if name not in self.inputs:
            raise KeyError('unknown input %r' % name)
        self._last.pop(name, None)
        return self._decide(now_s)

    def holds_command(self, name: str) -> bool:
        """True while input ``name`` has a command that has not been released."""
        return name in self._last

    def set_lock(self, name: str, now_s: float, engaged: bool) -> Optional[Tuple[float, float]]:
        """Engage or release lock ``name``; returns what to publish now (see ``tick``)."""
        if name not in self.locks:
            raise KeyError('unknown lock %r' % name)
        self._lock_state[name] = (float(now_s), bool(engaged))
        return self._decide(now_s)

    def tick(self, now_s: float) -> Optional[Tuple[float, float]]:
        """What to publish at the output rate: zero while a lock holds the base, zero once
        when the base has just lost its owner (it timed out), the new owner's latest
        command when the base has just changed hands, None otherwise (an input's commands
        are passed on as they arrive, by ``command``)."""
        return self._decide(now_s)

    def _decide(self, now_s, sender=None):
        owner = self.owner(now_s)
        previous, self._owner = self._owner, owner
        if owner in self.locks:
            return (0.0, 0.0)
        if not owner:
            return (0.0, 0.0) if previous else None
        if owner == sender or owner != previous:
            _, v, w = self._last[owner]
            return (v, w)
        return None

    # -- who drives --------------------------------------------------------------------
    def engaged_lock(self, now_s: float) -> Optional[MuxLock]:
        """The highest-priority lock engaged now, or None."""
        best = None
        for name, (stamp_s, engaged) in self._lock_state.items():
            lock = self.locks[name]
            fresh = lock.timeout_s <= 0.0 or now_s - stamp_s <= lock.timeout_s
            if engaged and fresh and (best is None or lock.priority > best.priority):
                best = lock
        return best

    def active_input(self, now_s: float) -> Optional[MuxInput]:
        """The highest-priority input with a fresh command, or None."""
        best = None
        for name, (stamp_s, _, _) in self._last.items():
            source = self.inputs[name]
            # A command stamped ahead of the clock came before the clock jumped back: not fresh.
            fresh = -FUTURE_TOLERANCE_S <= now_s - stamp_s <= source.timeout_s
            if fresh and (best is None or source.priority > best.priority):
                best = source
        return best

    def owner(self, now_s: float) -> str:
        """Name of the lock or input that holds the base now ('' when none does)."""
        lock, source = self.engaged_lock(now_s), self.active_input(now_s)
        if lock is not None and (source is None or lock.priority >= source.priority):
            return lock.name
        return source.name if source is not None else ''

    def priority_of(self, name: str) -> int:
        item = self.inputs.get(name) or self.locks.get(name)
        if item is None:
            raise KeyError('unknown input or lock %r' % name)
        return item.priority

    def outranks(self, owner: str, name: str) -> bool:
        """True when ``owner`` (an input or lock, '' = none) keeps input ``name`` off the base."""
        return bool(owner) and owner != name and self.priority_of(owner) >= self.priority_of(name)


@dataclass(frozen=True)
class MuxInputParams:
    """~inputs/<name>/*: one velocity source (config/cmd_vel_mux.yaml)."""
    topic: str = parameter('', '-', NonEmpty())
    priority: int = parameter(0, '-', Bounds(0, 255))
    timeout_s: float = parameter(0.5, 's', Bounds(0.0, low_open=True))


@dataclass(frozen=True)
class MuxLockParams:
    """~locks/<name>/*: one stop switch (config/cmd_vel_mux.yaml)."""
    topic: str = parameter('', '-', NonEmpty())
    priority: int = parameter(0, '-', Bounds(0, 255))
    timeout_s: float = parameter(0.0, 's', Bounds(0.0))


@dataclass(frozen=True)
class CmdVelMuxParams:
    """The node's own keys beside ``inputs`` and ``locks``."""
    output_topic: str = parameter('/cmd_vel', '-', NonEmpty())
    rate_hz: float = parameter(20.0, 'Hz', Bounds(0.0, 100.0, low_open=True))


MUX_GROUPS = (('inputs', MuxInputParams, MuxInput), ('locks', MuxLockParams, MuxLock))


def mux_from_config(config: dict):
    """(VelocityMux, {name: topic}) from config/cmd_vel_mux.yaml's ``inputs`` and ``locks``
    mappings (``{name: {topic, priority, timeout_s}}``, each entry read as MuxInputParams or
    MuxLockParams, every key required); ValueError (ParamError) naming the parameter."""
    built = {'inputs': [], 'locks': []}
    topics = {}
    get = dict_getter(config)
    for group, params_class, kind in MUX_GROUPS:
        entries = config.get(group) or {}
        if not isinstance(entries, dict):
            raise ParamError('parameter ~%s must be a mapping of name: {topic, priority, timeout_s}' % group)
        for name, entry in entries.items():
            where = '~%s/%s/' % (group, name)
            if not isinstance(entry, dict):
                raise ParamError('parameter %s must be a mapping {topic, priority, timeout_s}' % where.rstrip('/'))
            p = read_dataclass(params_class, get, where, required=True)
            built[group].append(kind(str(name), p.priority, p.timeout_s))
            topics[str(name)] = p.topic
    if len(set(topics.values())) != len(topics):
        raise ParamError('parameters ~inputs/*/topic and ~locks/*/topic must all differ')
    return VelocityMux(built['inputs'], built['locks']), topics
