"""What a node says about its own health, as plain numbers (no ROS).

Each monitor is fed from a node's callbacks (`tick`, `note`, `mark`, `set`) with the node's
clock and asked for a `Report` (a diagnostic_msgs/DiagnosticStatus level, a one-line message
and key/value pairs) when /diagnostics is published; follower_nav.ros_health turns the
reports into DiagnosticStatus messages with Debian's diagnostic_updater.

- StreamMonitor: an input topic's rate and age ("no image on /camera/rgb/image_raw for 3.2 s").
- EventMonitor: things that went wrong lately (frames skipped, planner failures), with the last reason.
- QuietMonitor: something that should happen from time to time ("nobody detected for 12.0 s").
- DurationMonitor: how long a step takes (detector latency), mean and worst over a window.
- StatusMonitor: the latest state of something (a transform, the map, the state machine).

A clock that jumps backwards (a bag played again) restarts every monitor: their ages and
rates would otherwise be negative or frozen.
"""
import collections
import math
from dataclasses import dataclass
from typing import Callable, Deque, Optional, Sequence, Tuple, Union

OK, WARN, ERROR, STALE = 0, 1, 2, 3        # diagnostic_msgs/DiagnosticStatus levels
LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR', STALE: 'STALE'}


@dataclass(frozen=True)
class Report:
    """One DiagnosticStatus: level, message and (key, value) pairs."""
    level: int
    message: str
    values: Tuple[Tuple[str, str], ...] = ()


def worst(reports: Sequence[Report]) -> Report:
    """One report for several: the highest level, the messages at that level, all the values."""
    if not reports:
        return Report(OK, 'nothing to report')
    level = max(r.level for r in reports)
    message = '; '.join(r.message for r in reports if r.level == level and r.message)
    values = tuple(kv for r in reports for kv in r.values)
    return Report(level, message, values)


def _fmt(value: float, digits: int = 2) -> str:
    return ('%.' + str(digits) + 'f') % value if math.isfinite(value) else str(value)


class _Clocked:
    """Remembers the first and latest time seen; a clock going back restarts the monitor."""
    JUMP_TOLERANCE_S = 1e-3

    def __init__(self):
        self.started_s: Optional[float] = None
        self.latest_s: Optional[float] = None

    def _clock(self, now_s: float) -> None:
        if self.latest_s is not None and now_s < self.latest_s - self.JUMP_TOLERANCE_S:
            self.restart(now_s)
        if self.started_s is None:
            self.started_s = now_s
        self.latest_s = now_s if self.latest_s is None else max(self.latest_s, now_s)

    def restart(self, now_s: float) -> None:
        self.started_s, self.latest_s = now_s, now_s


class StreamMonitor(_Clocked):
    """Rate and age of the messages of one input.

    ERROR when nothing came for `timeout_s` (or nothing at all `timeout_s` after the start),
    WARN below `min_rate_hz` (0: no rate check) over the last `window_s`, else OK.
    """

    def __init__(self, what: str, timeout_s: float, min_rate_hz: float = 0.0, window_s: float = 5.0):
        super().__init__()
        if timeout_s <= 0 or min_rate_hz < 0 or window_s <= 0:
            raise ValueError('StreamMonitor(%r): timeout_s and window_s must be > 0, min_rate_hz >= 0' % what)
        self.what, self.timeout_s, self.min_rate_hz, self.window_s = what, timeout_s, min_rate_hz, window_s
        self.count = 0
        self.last_s: Optional[float] = None
        self.ticks: Deque[float] = collections.deque()

    def restart(self, now_s: float) -> None:
        super().restart(now_s)
        self.last_s = None
        self.ticks.clear()

    def tick(self, now_s: float) -> None:
        self._clock(now_s)
        self.count += 1
        self.last_s = now_s
        self.ticks.append(now_s)
        self._trim(now_s)

    def _trim(self, now_s: float) -> None:
        while self.ticks and self.ticks[0] <= now_s - self.window_s:
            self.ticks.popleft()

    def rate_hz(self, now_s: float) -> float:
        """Messages per second over the last window (over the time since the start, if shorter)."""
        self._trim(now_s)
        span_s = min(self.window_s, now_s - self.started_s) if self.started_s is not None else 0.0
        return len(self.ticks) / span_s if span_s > 0 else 0.0

    def age_s(self, now_s: float) -> float:
        return math.inf if self.last_s is None else now_s - self.last_s

    def report(self, now_s: float) -> Report:
        self._clock(now_s)
        age_s, rate_hz = self.age_s(now_s), self.rate_hz(now_s)
        values = (('%s rate (Hz)' % self.what, _fmt(rate_hz, 1)), ('%s age (s)' % self.what, _fmt(age_s)),
                  ('%s count' % self.what, str(self.count)))
        if self.last_s is None:
            waited_s = now_s - self.started_s
            level = ERROR if waited_s > self.timeout_s else WARN
            return Report(level, 'no %s received (waited %.1f s)' % (self.what, waited_s), values)
        if age_s > self.timeout_s:
            return Report(ERROR, 'no %s for %.1f s' % (self.what, age_s), values)
        if self.min_rate_hz > 0 and now_s - self.started_s >= self.window_s and rate_hz < self.min_rate_hz:
            return Report(WARN, '%s at %.1f Hz < %.1f Hz' % (self.what, rate_hz, self.min_rate_hz), values)
        return Report(OK, '%s at %.1f Hz' % (self.what, rate_hz), values)


class EventMonitor(_Clocked):
    """Counts events (skipped frames, failures): `level` while one happened in the last window_s."""

    def __init__(self, what: str, window_s: float = 10.0, level: int = WARN):
        super().__init__()
        self.what, self.window_s, self.level = what, window_s, level
        self.total = 0
        self.times: Deque[float] = collections.deque()
        self.last_detail = ''

    def restart(self, now_s: float) -> None:
        super().restart(now_s)
        self.times.clear()

    def note(self, now_s: float, detail: str = '') -> None:
        self._clock(now_s)
        self.total += 1
        self.times.append(now_s)
        self.last_detail = detail

    def recent(self, now_s: float) -> int:
        while self.times and self.times[0] < now_s - self.window_s:
            self.times.popleft()
        return len(self.times)

    def report(self, now_s: float) -> Report:
        self._clock(now_s)
        recent = self.recent(now_s)
        values = (('%s (total)' % self.what, str(self.total)),
                  ('%s (last %.0f s)' % (self.what, self.window_s), str(recent)))
        if self.last_detail:
            values += (('last %s' % self.what, self.last_detail),)
        if recent:
            detail = ': %s' % self.last_detail if self.last_detail else ''
            return Report(self.level, '%d %s in %.0f s%s' % (recent, self.what, self.window_s, detail), values)
        return Report(OK, 'no %s' % self.what, values)


class QuietMonitor(_Clocked):
    """`level` when `mark` has not been called for `after_s` (counted from the start too):
    e.g. QuietMonitor('nobody detected', 10.0) reports 'nobody detected for 12.0 s'."""

    def __init__(self, what: str, after_s: float, level: int = WARN):
        super().__init__()
        self.what, self.after_s, self.level = what, after_s, level
        self.last_s: Optional[float] = None

    def restart(self, now_s: float) -> None:
        super().restart(now_s)
        self.last_s = None

    def mark(self, now_s: float) -> None:
        self._clock(now_s)
        self.last_s = now_s

    def quiet_s(self, now_s: float) -> float:
        self._clock(now_s)
        return now_s - (self.last_s if self.last_s is not None else self.started_s)

    def report(self, now_s: float) -> Report:
        quiet_s = self.quiet_s(now_s)
        values = (('%s for (s)' % self.what, _fmt(quiet_s, 1)),)
        if quiet_s > self.after_s:
            return Report(self.level, '%s for %.1f s' % (self.what, quiet_s), values)
        return Report(OK, '', values)


class DurationMonitor(_Clocked):
    """How long a step takes: mean and worst over the last window; WARN when the mean exceeds warn_s."""

    def __init__(self, what: str, warn_s: float, window_s: float = 5.0):
        super().__init__()
        self.what, self.warn_s, self.window_s = what, warn_s, window_s
        self.samples: Deque[Tuple[float, float]] = collections.deque()

    def restart(self, now_s: float) -> None:
        super().restart(now_s)
        self.samples.clear()

    def add(self, now_s: float, duration_s: float) -> None:
        self._clock(now_s)
        if math.isfinite(duration_s):
            self.samples.append((now_s, duration_s))

    def report(self, now_s: float) -> Report:
        self._clock(now_s)
        while self.samples and self.samples[0][0] < now_s - self.window_s:
            self.samples.popleft()
        if not self.samples:
            return Report(OK, '', (('%s mean (ms)' % self.what, '-'),))
        durations = [d for _, d in self.samples]
        mean_s, max_s = sum(durations) / len(durations), max(durations)
        values = (('%s mean (ms)' % self.what, _fmt(1e3 * mean_s, 1)),
                  ('%s max (ms)' % self.what, _fmt(1e3 * max_s, 1)))
        if mean_s > self.warn_s:
            return Report(WARN, '%s %.0f ms > %.0f ms' % (self.what, 1e3 * mean_s, 1e3 * self.warn_s), values)
        return Report(OK, '%s %.0f ms' % (self.what, 1e3 * mean_s), values)


class StatusMonitor(_Clocked):
    """The latest state of something, set by the node: (level, message) and since when."""

    def __init__(self, level: int, message: str):
        super().__init__()
        self.level, self.message = level, message
        self.since_s: Optional[float] = None
        self.values: Tuple[Tuple[str, str], ...] = ()

    def set(self, now_s: float, level: int, message: str, values: Sequence[Tuple[str, str]] = ()) -> None:
        self._clock(now_s)
        if (level, message) != (self.level, self.message) or self.since_s is None:
            self.since_s = now_s
        self.level, self.message, self.values = level, message, tuple(values)

    def report(self, now_s: float) -> Report:
        self._clock(now_s)
        since = (('since (s)', _fmt(now_s - self.since_s, 1)),) if self.since_s is not None else ()
        return Report(self.level, self.message, self.values + since)


Source = Union[Callable[[float], Report], StreamMonitor, EventMonitor, QuietMonitor, DurationMonitor,
               StatusMonitor]


def report_of(sources: Sequence[Source], now_s: float) -> Report:
    """The worst of the sources' reports (a source is a monitor or a function now_s -> Report)."""
    return worst([s.report(now_s) if hasattr(s, 'report') else s(now_s) for s in sources])
