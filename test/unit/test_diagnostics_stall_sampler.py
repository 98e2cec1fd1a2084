"""The stall sampler (person_follower.diagnostics.stall_sampler): hand-checked records and causes."""
import json
import os
import threading
import time

import pytest

from follower_nav.ros_params import ParamError
from person_follower.diagnostics import stall_sampler as ss
from person_follower.diagnostics.stall_sampler import (
    GcTimer, StallSampler, StallSamplerParams, classify, explain_gaps, read_schedstat, stall_summary,
    start_from_params)


def test_a_cause_is_named_when_it_fills_half_of_the_lateness():
    assert classify(0.30, sampler_run_delay_s=0.01, gc_s=0.16) == 'gc'
    assert classify(0.30, sampler_run_delay_s=0.15, gc_s=0.0) == 'cpu'
    assert classify(0.30, sampler_run_delay_s=0.14, gc_s=0.0) == 'gil'
    assert classify(0.30, sampler_run_delay_s=None, gc_s=0.0) == 'unknown'


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def sampler_with(tmp_path, sleep_extra_s, run_delay_ns, gc_inside=None):
    """A sampler on a fake clock whose sleep lasts period + sleep_extra_s, its own schedstat a file
    whose run-queue time grows by run_delay_ns during the sleep, and optionally one collection
    (start offset, duration) inside the sleep."""
    clock = FakeClock()
    schedstat = tmp_path / 'schedstat'
    schedstat.write_text('5000000 1000000 7\n')
    records = []
    params = StallSamplerParams(enabled=True, period_s=0.01, late_s=0.1, timeline_period_s=0.0)
    sampler = StallSampler(params, records.append, stamp_clock=lambda: 42.0, clock=clock)

    def sleep(seconds):
        started = clock.now
        if gc_inside is not None:
            clock.now = started + gc_inside[0]
            sampler.gc_timer('start', {'generation': 2})
            clock.now += gc_inside[1]
            sampler.gc_timer('stop', {'generation': 2})
        clock.now = started + seconds + sleep_extra_s
        schedstat.write_text('6000000 %d 8\n' % (1000000 + run_delay_ns))
    sampler.sleep = sleep
    sampler._own_schedstat = str(schedstat)
    return sampler, records


def test_an_on_time_wake_up_is_no_stall(tmp_path):
    sampler, records = sampler_with(tmp_path, sleep_extra_s=0.05, run_delay_ns=0)
    assert sampler.step() is None and records == [] and sampler.wakeups == 1


def test_a_late_wake_up_spent_on_a_run_queue_is_the_cpu(tmp_path):
    sampler, records = sampler_with(tmp_path, sleep_extra_s=0.25, run_delay_ns=200_000_000)
    record = sampler.step()
    assert records == [record]
    assert record['late_s'] == pytest.approx(0.25) and record['sampler_run_queue_s'] == pytest.approx(0.2)
    assert record['cause'] == 'cpu' and record['stamp_s'] == 42.0 and record['gc'] == []
    assert 'MainThread' in record['stacks']
    assert any('test_a_late_wake_up_spent_on_a_run_queue_is_the_cpu' in line for line in record['stacks']['MainThread'])


def test_a_late_wake_up_not_runnable_is_the_gil(tmp_path):
    sampler, records = sampler_with(tmp_path, sleep_extra_s=0.25, run_delay_ns=20_000_000)
    assert sampler.step()['cause'] == 'gil'
    assert sampler.stalls_by_cause == {'gil': 1} and sampler.worst_late_s == pytest.approx(0.25)


def test_a_collection_inside_the_stall_is_timed_and_named(tmp_path):
    # the collection starts 0.05 s into the 0.01 s sleep that lasts 0.26 s, and runs 0.2 s: 0.2 s inside
    sampler, records = sampler_with(tmp_path, sleep_extra_s=0.25, run_delay_ns=0, gc_inside=(0.05, 0.2))
    record = sampler.step()
    assert record['cause'] == 'gc'
    assert record['gc'] == [{'generation': 2, 'inside_s': pytest.approx(0.2)}]


def test_collections_are_clipped_to_the_window():
    clock = FakeClock()
    timer = GcTimer(clock)
    for start, duration in ((1.0, 0.5), (3.0, 0.1)):
        clock.now = start
        timer('start', {'generation': 0})
        clock.now = start + duration
        timer('stop', {'generation': 0})
    assert [(g, s, round(i, 6)) for g, s, i in timer.between(1.2, 3.05)] == [(0, 1.0, 0.3), (0, 3.0, 0.05)]
    assert timer.between(1.6, 2.9) == []


def test_schedstat_of_this_thread_is_read_and_a_missing_file_is_none(tmp_path):
    times = read_schedstat('/proc/self/task/%d/schedstat' % threading.get_native_id())
    assert times is not None and times[0] > 0
    assert read_schedstat(str(tmp_path / 'none')) is None


def test_a_thread_holding_the_gil_makes_a_stall_that_names_it(tmp_path):
    """A real sampler thread beside one C call that keeps the GIL (a big integer's square): the
    sampler cannot run until the call returns, and its record shows where the main thread is."""
    records = []
    sampler = StallSampler(StallSamplerParams(enabled=True, period_s=0.01, late_s=0.1, timeline_period_s=0.05),
                           records.append)
    sampler.start()
    try:
        time.sleep(0.1)                        # the sampler runs and writes its first timeline row
        bits = 1_000_000
        while True:
            x = (1 << bits) - 1
            # The call's own CPU time: the GIL is held at least that long (also while the thread
            # waits for a core), whereas its wall time may include a wait for a core after it.
            started = time.thread_time()
            x * x                              # one C call that does not release the GIL
            held_s = time.thread_time() - started
            if held_s >= 0.15:
                break
            bits = bits * 3 // 2
        time.sleep(0.05)
    finally:
        sampler.stop()
    stalls = [r for r in records if r['kind'] == 'stall']
    longest = max(stalls, key=lambda r: r['late_s'])
    assert longest['late_s'] >= held_s - 0.02     # the sampler's due time fell at most one period into the call
    assert any('test_a_thread_holding_the_gil_makes_a_stall_that_names_it' in line
               for line in longest['stacks']['MainThread'])
    assert 'stall_sampler' not in longest['stacks']           # its own stack is left out
    rows = [r for r in records if r['kind'] == 'timeline']
    assert rows and all('MainThread' in r['threads_ms'] for r in rows)


def test_the_hook_is_off_without_its_parameters_and_refuses_bad_ones(tmp_path):
    params = {}
    assert start_from_params(lambda name, default=None: params.get(name, default)) is None
    params['~stall_sampler'] = {'enabled': False}
    assert start_from_params(lambda name, default=None: params.get(name, default)) is None
    params['~stall_sampler'] = {'enabled': True, 'late_ms': 100}
    with pytest.raises(ParamError, match='~stall_sampler/late_ms'):
        start_from_params(lambda name, default=None: params.get(name, default))
    params['~stall_sampler'] = {'enabled': True, 'period_s': 0.05, 'late_s': 0.05}
    with pytest.raises(ParamError, match='late_s'):
        start_from_params(lambda name, default=None: params.get(name, default))


def test_the_hook_starts_a_sampler_that_writes_json_lines(tmp_path):
    out = tmp_path / 'stalls.jsonl'
    params = {'~stall_sampler': {'enabled': True, 'timeline_period_s': 0.02, 'output_path': str(out)}}
    logged = []
    sampler = start_from_params(lambda name, default=None: params.get(name, default), lambda: 7.5, logged.append)
    try:
        time.sleep(0.1)
    finally:
        sampler.stop()
    sampler.sink.close()
    lines = [json.loads(line) for line in out.read_text().splitlines()]
    assert lines[-1]['kind'] == 'summary' and lines[-1]['wakeups'] == sampler.wakeups >= 1
    assert any(r['kind'] == 'timeline' and r['stamp_s'] == 7.5 for r in lines)
    assert logged and 'stall sampler' in logged[0]


def test_a_gap_is_explained_by_the_rows_and_stalls_inside_it():
    records = [
        {'kind': 'timeline', 'stamp_s': 10.0, 'span_ms': 100.0, 'threads_ms': {'detector': [5.0, 1.0]}},
        {'kind': 'stall', 'stamp_s': 10.25, 'late_s': 0.2, 'cause': 'cpu', 'sampler_run_queue_s': 0.15},
        {'kind': 'timeline', 'stamp_s': 10.1, 'span_ms': 100.0, 'threads_ms': {'detector': [10.0, 80.0]}},
        {'kind': 'timeline', 'stamp_s': 10.25, 'span_ms': 150.0,
         'threads_ms': {'detector': [20.0, 100.0], 'flow': [1.0, 0.0]}},
        {'kind': 'timeline', 'stamp_s': 10.5, 'span_ms': 250.0, 'threads_ms': {'detector': [50.0, 0.0]}},
        {'kind': 'timeline', 'stamp_s': 10.6, 'span_ms': 100.0, 'threads_ms': {'detector': [99.0, 0.0]}},
    ]
    (gap,) = explain_gaps(records, [(10.0, 10.2)])
    # rows after 10.0 up to the first after 10.2: 10.1 and 10.25, 250 ms between them
    assert gap['gap_s'] == 0.2 and gap['rows_span_ms'] == 250.0
    assert gap['threads_ms']['detector'] == {'cpu': 30.0, 'run_queue': 180.0, 'other': 40.0}
    assert gap['threads_ms']['flow'] == {'cpu': 1.0, 'run_queue': 0.0, 'other': 249.0}
    assert gap['stalls'] == [{'stamp_s': 10.25, 'late_s': 0.2, 'cause': 'cpu'}]
    # a gap closed by a row stamped late (the starved process's clock lagging): that row is taken
    (late,) = explain_gaps(records, [(10.26, 10.45)])
    assert late['rows_span_ms'] == 250.0 and late['threads_ms']['detector']['cpu'] == 50.0 and late['stalls'] == []
    summary = stall_summary(records, 10.0, 11.0)
    assert summary == {'stalls': 1, 'by_cause': {'cpu': 1}, 'late_s_p50': 0.2, 'late_s_max': 0.2,
                       'run_queue_share_of_late': 0.75}
    assert stall_summary(records, 11.0, 12.0)['stalls'] == 0


def test_thread_deltas_count_a_new_thread_from_zero():
    assert ss.time_deltas_ms({'a': (3_000_000, 1_000_000), 'b': (500_000, 0)}, {'a': (1_000_000, 1_000_000)}) == \
        {'a': [2.0, 0.0], 'b': [0.5, 0.0]}


def test_process_times_sum_this_process_threads():
    cpu_ns, wait_ns = ss.process_times(os.getpid())
    assert cpu_ns > 0 and wait_ns >= 0
    assert ss.process_times(2 ** 22 + 12345) is None          # above pid_max's usual limit: no such process


def test_a_process_timeline_window_takes_the_samples_round_it():
    stamp = [0.0]
    fake = {'identifier': iter([(0, 0), (50_000_000, 10_000_000), (60_000_000, 200_000_000)])}
    timeline = ss.ProcessTimeline({'identifier': 1}, lambda: stamp[0], times=lambda pid: next(fake['identifier']))
    for t in (1.0, 1.1, 1.4):
        stamp[0] = t
        timeline.sample()
    timeline.samples = [(s, mono, times) for (s, _m, times), mono in zip(timeline.samples, (10.0, 10.1, 10.4))]
    window = timeline.between(1.05, 1.3)       # from the 1.0 sample to the 1.4 one: 400 ms
    assert window == {'span_ms': 400.0, 'processes': {'identifier': {'cpu': 60.0, 'run_queue': 200.0, 'other': 140.0}}}
    assert timeline.between(0.5, 1.3) is None
