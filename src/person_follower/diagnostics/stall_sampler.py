"""What stops a Python process from answering for a while (issue 14 item 3): a sampler thread.

Under load the detector publishes its frames with gaps of 0.3-0.4 s although its input comes
every 0.04 s, and the controller's 0.3 s people watchdog stops the robot. A gap inside one
process has three usual causes, and each leaves a different trace:

- **the CPU**: the process's threads are runnable but no core is free. The kernel counts the
  time each thread waits on a run queue (``/proc/self/task/<tid>/schedstat``, 2nd field).
- **the GIL**: one thread holds the interpreter lock (a long C call that does not release it, or
  a busy Python thread that is slow to hand it over), and the others sleep waiting for it: they
  are neither on a core nor on a run queue.
- **the garbage collector**: a collection runs with the GIL held (``gc.callbacks`` time it).

The sampler thread sleeps ``period_s`` at a time and measures how late it woke up. After the
kernel's timer has woken it, the only things it waits for are a core (counted in its own
run-queue time) and the GIL. A wake-up later than ``late_s`` is a *stall*; its record holds
how late it was, how much of that the sampler spent on a run queue, the collections that ran
in it, the system's CPU pressure (``/proc/pressure/cpu``), every thread's CPU and run-queue time
since the last timeline row, and every thread's stack at the wake-up (a thread that held the GIL
through a C call is still on the line that made the call). ``classify`` names the cause.
Every ``timeline_period_s`` it also writes one row of each thread's CPU and run-queue time, so
that a gap found afterwards in the node's output (by its stamps) can be put against what each
thread did at that moment, stall or not.

Plain Python, no rospy: a node starts it with one line, ``start_from_params(rospy.get_param,
rospy.get_time, rospy.loginfo)``; it does nothing unless the node's private parameters hold
``stall_sampler/enabled: true`` (config/stall_sampler.yaml documents them). The records go to
``output_path`` as JSON lines (one object per stall, timeline row or summary, each with its
``kind``), and a summary line to the log every 30 s.
"""
import atexit
import gc
import json
import os
import sys
import threading
import time
import traceback
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Tuple

from follower_nav.ros_params import Bounds, ParamError, group, parameter, read_config_strict

SUMMARY_EVERY_S = 30.0          # a summary line in the log this often (wall time)
GC_HISTORY = 512                # collections remembered, to find those inside a stall
CAUSE_SHARE = 0.5               # a cause explains a stall when it accounts for this share of it


@dataclass(frozen=True)
class StallSamplerParams:
    """A node's ``~stall_sampler/`` parameters (config/stall_sampler.yaml)."""
    enabled: bool = parameter(False)
    period_s: float = parameter(0.01, 's', Bounds(0.001, 0.1))
    late_s: float = parameter(0.1, 's', Bounds(0.005, 5.0))
    timeline_period_s: float = parameter(0.1, 's', Bounds(0.0, 10.0))      # 0 = no timeline rows
    stack_depth: int = parameter(6, '-', Bounds(1, 50))
    output_path: str = parameter('', '-')                                   # '' = the log's summaries only

    def validate(self):
        if self.late_s <= self.period_s:
            raise ValueError('late_s (%g s) must exceed period_s (%g s): every wake-up would be a stall'
                             % (self.late_s, self.period_s))


@dataclass(frozen=True)
class StallSamplerNamespace:
    """config/stall_sampler.yaml's layout: the sampler's group, loaded into a node's namespace."""
    stall_sampler: StallSamplerParams = group(StallSamplerParams)


def read_schedstat(path: str) -> Optional[Tuple[int, int]]:
    """(time on a core, time waiting on a run queue) in ns from a schedstat file; None when it
    cannot be read (a thread that ended, a kernel without schedstats)."""
    try:
        with open(path) as f:
            on_cpu_ns, run_delay_ns = f.read().split()[:2]
        return int(on_cpu_ns), int(run_delay_ns)
    except (OSError, ValueError):
        return None


def read_cpu_pressure_us(path: str = '/proc/pressure/cpu') -> Optional[int]:
    """The system's total time (us) in which some runnable task waited for a core (PSI's 'some')."""
    try:
        with open(path) as f:
            for line in f:
                if line.startswith('some'):
                    return int(line.split('total=')[1])
    except (OSError, ValueError, IndexError):
        pass
    return None


def classify(late_s: float, sampler_run_delay_s: Optional[float], gc_s: float) -> str:
    """What made one wake-up late: 'gc' when collections fill at least half of the lateness,
    'cpu' when the sampler itself waited on a run queue that long, else 'gil' (it was not
    runnable, so it slept on the interpreter lock; nothing else is between its timer and its
    clock read). 'unknown' without the sampler's schedstat."""
    if gc_s >= CAUSE_SHARE * late_s:
        return 'gc'
    if sampler_run_delay_s is None:
        return 'unknown'
    if sampler_run_delay_s >= CAUSE_SHARE * late_s:
        return 'cpu'
    return 'gil'


class GcTimer:
    """Times every garbage collection through ``gc.callbacks``: (generation, start, duration)
    on the monotonic clock, the newest GC_HISTORY of them."""

    def __init__(self, clock: Callable[[], float] = time.monotonic):
        self.clock = clock
        self.collections: List[Tuple[int, float, float]] = []
        self._started: Optional[float] = None
        self._lock = threading.Lock()

    def __call__(self, phase: str, info: Dict) -> None:
        if phase == 'start':
            self._started = self.clock()
        elif phase == 'stop' and self._started is not None:
            with self._lock:
                self.collections.append((info.get('generation', -1), self._started, self.clock() - self._started))
                del self.collections[:-GC_HISTORY]
            self._started = None

    def install(self) -> None:
        if self not in gc.callbacks:
            gc.callbacks.append(self)

    def remove(self) -> None:
        if self in gc.callbacks:
            gc.callbacks.remove(self)

    def between(self, start: float, end: float) -> List[Tuple[int, float, float]]:
        """The collections that overlap [start, end], each clipped to it: (generation, start, seconds inside)."""
        with self._lock:
            collections = list(self.collections)
        out = []
        for generation, began, duration in collections:
            inside = min(end, began + duration) - max(start, began)
            if inside > 0.0:
                out.append((generation, began, inside))
        return out


def thread_names() -> Dict[int, Tuple[int, str]]:
    """{Python thread ident: (kernel thread id, name)} of the live threads."""
    return {t.ident: (t.native_id, t.name) for t in threading.enumerate() if t.ident is not None}


def thread_times(threads: Dict[int, Tuple[int, str]]) -> Dict[str, Tuple[int, int]]:
    """{thread name: (on-core ns, run-queue ns)} from each thread's schedstat; threads of the same
    name (rospy's) get their kernel id appended."""
    out = {}
    for native_id, name in threads.values():
        times = read_schedstat('/proc/self/task/%d/schedstat' % native_id)
        if times is not None:
            out[name if name not in out else '%s/%d' % (name, native_id)] = times
    return out


def time_deltas_ms(now: Dict[str, Tuple[int, int]], before: Dict[str, Tuple[int, int]]) -> Dict[str, List[float]]:
    """{thread: [ms on a core, ms on a run queue]} between two thread_times snapshots (threads
    new since `before` from zero)."""
    out = {}
    for name, (cpu_ns, wait_ns) in now.items():
        cpu0, wait0 = before.get(name, (0, 0))
        out[name] = [round((cpu_ns - cpu0) / 1e6, 2), round((wait_ns - wait0) / 1e6, 2)]
    return out


def stacks(depth: int, skip_ident: Optional[int] = None) -> Dict[str, List[str]]:
    """{thread name: its innermost `depth` frames as 'file:line function'}, the sampler's own left out."""
    names = {ident: name for ident, (_native, name) in thread_names().items()}
    out = {}
    for ident, frame in sys._current_frames().items():
        if ident == skip_ident:
            continue
        frames = traceback.extract_stack(frame)[-depth:]
        out[names.get(ident, str(ident))] = ['%s:%d %s' % (os.path.basename(f.filename), f.lineno, f.name)
                                             for f in frames]
    return out


class StallSampler:
    """The sampler thread (see the module's docstring). ``sink`` takes each record (a dict);
    ``stamp_clock`` (a node's ROS time, optional) labels the records so that they can be put
    against stamped messages."""

    def __init__(self, params: StallSamplerParams, sink: Callable[[Dict], None],
                 stamp_clock: Optional[Callable[[], float]] = None,
                 clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep):
        self.p = params
        self.sink = sink
        self.stamp_clock = stamp_clock
        self.clock = clock
        self.sleep = sleep
        self.gc_timer = GcTimer(clock)
        self.wakeups = 0
        self.stalls_by_cause: Dict[str, int] = {}
        self.worst_late_s = 0.0
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._own_schedstat = None         # path of the sampler thread's schedstat, once it runs
        self._timeline_due: Optional[float] = None
        self._last_woke: Optional[float] = None   # the previous wake-up, and at it:
        self._own_last = None                      # the sampler's schedstat
        self._pressure_last = None                 # the system's CPU pressure
        self._timeline_before: Dict[str, Tuple[int, int]] = {}
        self._timeline_at = 0.0                    # when the last row was taken (the clock's time)

    def stamp(self) -> Optional[float]:
        try:
            return round(self.stamp_clock(), 3) if self.stamp_clock is not None else None
        except Exception:      # a node's clock shutting down must not end the sampler
            return None

    def start(self) -> None:
        self.gc_timer.install()
        self._thread = threading.Thread(target=self.run, name='stall_sampler', daemon=True)
        self._thread.start()

    def stop(self, timeout_s: float = 1.0) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout_s)
        self.gc_timer.remove()

    def run(self) -> None:
        self._own_schedstat = '/proc/self/task/%d/schedstat' % threading.get_native_id()
        while not self._stop.is_set():
            self.step()

    def step(self) -> Optional[Dict]:
        """Sleep one period and check the wake-up: the stall's record, or None. Lateness is counted
        from the previous wake-up, so that a wait for the GIL anywhere in the loop (its file reads
        release it) counts, not only the one after the sleep."""
        if self._last_woke is None:
            self._last_woke = self.clock()
            self._own_last = read_schedstat(self._own_schedstat) if self._own_schedstat else None
            self._pressure_last = read_cpu_pressure_us()
        self.sleep(self.p.period_s)
        woke = self.clock()
        late_s = woke - self._last_woke - self.p.period_s
        own_now = read_schedstat(self._own_schedstat) if self._own_schedstat else None
        pressure_now = read_cpu_pressure_us()
        self.wakeups += 1
        record = None
        if late_s > self.p.late_s:
            record = self.stall_record(self._last_woke + self.p.period_s, woke, late_s,
                                       (self._own_last, own_now), (self._pressure_last, pressure_now))
            self.sink(record)
        if self.p.timeline_period_s > 0.0 and (self._timeline_due is None or woke >= self._timeline_due):
            self.timeline_row(woke)
        # From this wake-up, not from the end of its checks: a wait for the GIL inside them counts too
        # (their own time, under 1 ms but for a stall's record of a few ms, is small beside late_s).
        self._last_woke, self._own_last, self._pressure_last = woke, own_now, pressure_now
        return record

    def stall_record(self, due: float, woke: float, late_s: float, own, pressure) -> Dict:
        """own, pressure: the sampler's schedstat and the system's CPU pressure at the previous
        wake-up and at this one."""
        (own_before, own_after), (pressure_before, pressure_after) = own, pressure
        run_delay_s = None if own_before is None or own_after is None else (own_after[1] - own_before[1]) / 1e9
        collections = self.gc_timer.between(due, woke)
        gc_s = sum(inside for _gen, _start, inside in collections)
        cause = classify(late_s, run_delay_s, gc_s)
        self.stalls_by_cause[cause] = self.stalls_by_cause.get(cause, 0) + 1
        self.worst_late_s = max(self.worst_late_s, late_s)
        return {
            'kind': 'stall', 'stamp_s': self.stamp(), 'wall_s': round(time.time(), 3),
            'late_s': round(late_s, 4), 'cause': cause,
            'sampler_run_queue_s': None if run_delay_s is None else round(run_delay_s, 4),
            'gc': [{'generation': g, 'inside_s': round(inside, 4)} for g, _start, inside in collections],
            'cpu_pressure_s': (None if pressure_before is None or pressure_after is None
                               else round((pressure_after - pressure_before) / 1e6, 4)),
            'threads_since_last_row_ms': (time_deltas_ms(thread_times(thread_names()), self._timeline_before)
                                          if self.p.timeline_period_s > 0.0 else None),
            'stacks': stacks(self.p.stack_depth, self._thread.ident if self._thread is not None else None),
        }

    def timeline_row(self, now: float) -> None:
        """Each thread's CPU and run-queue time since the last row (the first row: since it started)."""
        times = thread_times(thread_names())
        if self._timeline_due is not None:
            self.sink({'kind': 'timeline', 'stamp_s': self.stamp(), 'wall_s': round(time.time(), 3),
                       'span_ms': round(1e3 * (now - self._timeline_at), 1),
                       'threads_ms': time_deltas_ms(times, self._timeline_before)})
        self._timeline_before = times
        self._timeline_at = now
        self._timeline_due = now + self.p.timeline_period_s

    def summary(self) -> Dict:
        return {'kind': 'summary', 'stamp_s': self.stamp(), 'wall_s': round(time.time(), 3),
                'wakeups': self.wakeups, 'stalls': dict(self.stalls_by_cause),
                'worst_late_s': round(self.worst_late_s, 4),
                'gc_collections': len(self.gc_timer.collections)}


class JsonLinesSink:
    """Records appended to a file, one JSON object a line, flushed at least once a second and at exit;
    a summary to `log` every SUMMARY_EVERY_S."""

    def __init__(self, path: str, log: Callable[[str], None], summary: Callable[[], Dict]):
        self.file = open(path, 'a') if path else None
        self.log = log
        self.summary = summary
        self.flushed = self.summarised = time.monotonic()
        self.lock = threading.Lock()
        atexit.register(self.close)

    def __call__(self, record: Dict) -> None:
        now = time.monotonic()
        with self.lock:
            if self.file is not None and not self.file.closed:
                self.file.write(json.dumps(record, separators=(',', ':')) + '\n')
                if now - self.flushed >= 1.0:
                    self.file.flush()
                    self.flushed = now
        if now - self.summarised >= SUMMARY_EVERY_S:
            self.summarised = now
            self.log('stall sampler: %s' % json.dumps(self.summary()))

    def close(self) -> None:
        with self.lock:
            if self.file is not None and not self.file.closed:
                self.file.write(json.dumps(self.summary(), separators=(',', ':')) + '\n')
                self.file.close()


def start_from_params(get_param: Callable, stamp_clock: Optional[Callable[[], float]] = None,
                      log: Callable[[str], None] = print) -> Optional[StallSampler]:
    """A node's one-line hook: the sampler started when ``~stall_sampler/enabled`` is true, else None
    (nothing runs). The ``~stall_sampler`` namespace is read strictly (a misspelt key is a
    ParamError, which the node reports as a configuration error); when it is absent the sampler is off."""
    config = get_param('~stall_sampler', None)
    if not config:
        return None
    if not isinstance(config, dict):
        raise ParamError('parameter ~stall_sampler must be a mapping (got %r)' % (config,))
    params = read_config_strict(StallSamplerParams, config, prefix='~stall_sampler/', required=False)
    if not params.enabled:
        return None
    holder: List[StallSampler] = []
    sink = JsonLinesSink(params.output_path, log, lambda: holder[0].summary())
    sampler = StallSampler(params, sink, stamp_clock)
    holder.append(sampler)
    sampler.start()
    log('stall sampler: every %.0f ms, a wake-up %.0f ms late is a stall; records to %s'
        % (1e3 * params.period_s, 1e3 * params.late_s, params.output_path or 'the log only'))
    return sampler


def read_records(path: str) -> List[Dict]:
    """The records of a sampler's JSON-lines file (a line cut short by a kill is left out)."""
    out = []
    with open(path) as f:
        for line in f:
            try:
                out.append(json.loads(line))
            except ValueError:
                continue
    return out


def explain_gaps(records: List[Dict], gaps: List[Tuple[float, float]]) -> List[Dict]:
    """For each gap (start stamp, end stamp; s, the node's clock) in a node's output: the stalls
    recorded in it and what each thread did over it, summed from the timeline rows from the first
    one stamped after its start up to the first one stamped after its end (a row covers the
    `span_ms` before it; a starved process's clock can lag, so the row that closes the gap is taken
    whatever its stamp): ms on a core, ms waiting on a run queue, and the rest of the rows' span
    (sleeping: waiting for input, a lock or the GIL)."""
    stalls = [r for r in records if r.get('kind') == 'stall' and r.get('stamp_s') is not None]
    rows = sorted((r for r in records if r.get('kind') == 'timeline' and r.get('stamp_s') is not None),
                  key=lambda r: r['stamp_s'])
    out = []
    for start_s, end_s in gaps:
        inside = []
        for row in rows:
            if row['stamp_s'] > start_s:
                inside.append(row)
                if row['stamp_s'] > end_s:
                    break
        closed_s = inside[-1]['stamp_s'] if inside else end_s
        threads: Dict[str, List[float]] = {}
        for row in inside:
            for name, (cpu_ms, wait_ms) in row['threads_ms'].items():
                total = threads.setdefault(name, [0.0, 0.0])
                total[0] += cpu_ms
                total[1] += wait_ms
        span_ms = sum(row['span_ms'] for row in inside)
        out.append({
            'start_s': round(start_s, 3), 'gap_s': round(end_s - start_s, 3),
            'stalls': [{'stamp_s': s['stamp_s'], 'late_s': s['late_s'], 'cause': s['cause']}
                       for s in stalls if start_s < s['stamp_s'] <= closed_s],
            'rows_span_ms': round(span_ms, 1),
            'threads_ms': {name: {'cpu': round(cpu, 1), 'run_queue': round(wait, 1),
                                  'other': round(max(0.0, span_ms - cpu - wait), 1)}
                           for name, (cpu, wait) in sorted(threads.items())},
        })
    return out


def stall_summary(records: List[Dict], start_s: float, end_s: float) -> Dict:
    """The stalls stamped in [start_s, end_s]: counts by cause, lateness p50 / max, and the share of the
    sampler's lateness spent on a run queue."""
    stalls = [r for r in records if r.get('kind') == 'stall' and r.get('stamp_s') is not None
              and start_s <= r['stamp_s'] <= end_s]
    late = sorted(r['late_s'] for r in stalls)
    by_cause: Dict[str, int] = {}
    for r in stalls:
        by_cause[r['cause']] = by_cause.get(r['cause'], 0) + 1
    queued = sum(r['sampler_run_queue_s'] or 0.0 for r in stalls)
    return {'stalls': len(stalls), 'by_cause': by_cause,
            'late_s_p50': late[len(late) // 2] if late else None, 'late_s_max': late[-1] if late else None,
            'run_queue_share_of_late': round(queued / sum(late), 3) if late else None}


def process_times(pid: int) -> Optional[Tuple[int, int]]:
    """(time on a core, time waiting on a run queue) in ns of all the threads of process `pid`
    (those alive now); None when the process is gone."""
    try:
        tasks = os.listdir('/proc/%d/task' % pid)
    except OSError:
        return None
    cpu_ns = wait_ns = 0
    for tid in tasks:
        times = read_schedstat('/proc/%d/task/%s/schedstat' % (pid, tid))
        if times is not None:
            cpu_ns += times[0]
            wait_ns += times[1]
    return cpu_ns, wait_ns


class ProcessTimeline:
    """Other processes seen from outside (no hook in them): every `period_s`, each one's CPU and
    run-queue time with the stamp of `stamp_clock` (e.g. an observer's ROS time), so that a late
    message can be put against what each process of the pipeline did meanwhile. A thread that ends
    takes its times with it, so a window's figures are a lower bound for a process whose threads come
    and go (rospy's connection threads live as long as their connections)."""

    def __init__(self, pids: Dict[str, int], stamp_clock: Callable[[], float], period_s: float = 0.1,
                 times: Callable[[int], Optional[Tuple[int, int]]] = process_times):
        self.pids = dict(pids)
        self.stamp_clock = stamp_clock
        self.period_s = period_s
        self.times = times
        self.samples: List[Tuple[float, float, Dict[str, Tuple[int, int]]]] = []   # (stamp, monotonic, times)
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def sample(self) -> None:
        now = {name: t for name, t in ((name, self.times(pid)) for name, pid in self.pids.items()) if t is not None}
        self.samples.append((self.stamp_clock(), time.monotonic(), now))

    def start(self) -> None:
        def run():
            while not self._stop.is_set():
                self.sample()
                self._stop.wait(self.period_s)
        self._thread = threading.Thread(target=run, name='process_timeline', daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(1.0)

    def between(self, start_s: float, end_s: float) -> Optional[Dict]:
        """{process: {'cpu', 'run_queue', 'other'} ms} from the last sample stamped at or before
        start_s to the first at or after end_s ('other': the rest of the wall time between them, summed
        over no thread: a process that sleeps has 'other' near the span, one on a core near 0), and the
        span in ms; None without samples round the window."""
        before = [s for s in self.samples if s[0] <= start_s]
        after = [s for s in self.samples if s[0] >= end_s]
        if not before or not after:
            return None
        (_, mono0, times0), (_, mono1, times1) = before[-1], after[0]
        span_ms = 1e3 * (mono1 - mono0)
        out = {}
        for name, (cpu1, wait1) in times1.items():
            if name not in times0:
                continue
            cpu_ms, wait_ms = (cpu1 - times0[name][0]) / 1e6, (wait1 - times0[name][1]) / 1e6
            out[name] = {'cpu': round(cpu_ms, 1), 'run_queue': round(wait_ms, 1),
                         'other': round(max(0.0, span_ms - cpu_ms - wait_ms), 1)}
        return {'span_ms': round(span_ms, 1), 'processes': out}
