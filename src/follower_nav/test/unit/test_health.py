"""follower_nav.health: the monitors behind /diagnostics, with hand-checkable times."""
import pytest

from follower_nav.health import (ERROR, OK, WARN, DurationMonitor, EventMonitor, QuietMonitor, Report,
                                 StatusMonitor, StreamMonitor, report_of, worst)


def test_stream_waits_then_errors_without_messages():
    camera = StreamMonitor('image', timeout_s=1.0)
    assert camera.report(10.0).level == WARN                 # just started
    r = camera.report(11.5)
    assert r.level == ERROR and r.message == 'no image received (waited 1.5 s)'


def test_stream_rate_and_age():
    scan = StreamMonitor('scan', timeout_s=0.5, min_rate_hz=8.0, window_s=2.0)
    for i in range(21):                                       # 10 Hz for 2 s
        scan.tick(100.0 + 0.1 * i)
    r = scan.report(102.0)
    assert r.level == OK and r.message == 'scan at 10.0 Hz'   # 20 ticks in (100, 102] over 2 s
    assert ('scan count', '21') in r.values
    r = scan.report(102.7)                                    # 0.7 s since the last scan
    assert r.level == ERROR and r.message == 'no scan for 0.7 s'


def test_stream_slow_rate_warns_after_a_full_window():
    odom = StreamMonitor('odom', timeout_s=1.0, min_rate_hz=5.0, window_s=2.0)
    for i in range(9):                                        # 2 Hz
        odom.tick(0.5 * i)
    r = odom.report(4.1)
    assert r.level == WARN and r.message.startswith('odom at 2.0 Hz < 5.0 Hz')


def test_clock_jumping_back_restarts_a_stream():
    images = StreamMonitor('image', timeout_s=1.0)
    images.tick(50.0)
    assert images.report(50.5).level == OK
    r = images.report(3.0)                                    # a bag played again from its start
    assert r.level == WARN and r.message.startswith('no image received')
    images.tick(3.1)
    assert images.report(3.2).level == OK


def test_events_in_the_window():
    skipped = EventMonitor('frames skipped', window_s=10.0)
    assert skipped.report(0.0).level == OK
    skipped.note(1.0, 'truncated data')
    skipped.note(2.0, 'encoding 8UC3?')
    r = skipped.report(5.0)
    assert r.level == WARN and r.message == '2 frames skipped in 10 s: encoding 8UC3?'
    assert ('frames skipped (total)', '2') in r.values
    assert skipped.report(12.5).level == OK                   # both older than 10 s
    assert skipped.total == 2


def test_quiet_counts_from_the_start_and_from_the_last_mark():
    nobody = QuietMonitor('nobody detected', after_s=10.0)
    assert nobody.report(0.0).level == OK
    assert nobody.report(10.0).level == OK       # more than after_s, not as long
    r = nobody.report(10.5)
    assert r.level == WARN and r.message == 'nobody detected for 10.5 s'
    nobody.mark(11.0)
    assert nobody.report(20.0).level == OK
    assert nobody.report(21.5).message == 'nobody detected for 10.5 s'


def test_duration_mean_and_max():
    latency = DurationMonitor('detect', warn_s=0.1, window_s=5.0)
    for t, d in ((1.0, 0.02), (2.0, 0.04)):
        latency.add(t, d)
    r = latency.report(3.0)
    assert r.level == OK and r.message == 'detect 30 ms'
    assert ('detect max (ms)', '40.0') in r.values
    latency.add(4.0, 0.5)
    assert latency.report(4.0).level == WARN                  # mean 187 ms


def test_status_and_worst():
    tf = StatusMonitor(WARN, 'no frame yet')
    tf.set(1.0, ERROR, 'no transform camera_rgb_optical_frame -> map')
    r = report_of([tf, lambda now: Report(OK, 'fine', (('k', 'v'),))], 3.0)
    assert r.level == ERROR and r.message == 'no transform camera_rgb_optical_frame -> map'
    assert ('since (s)', '2.0') in r.values and ('k', 'v') in r.values
    assert worst([]).level == OK
    both = worst([Report(WARN, 'a'), Report(WARN, 'b'), Report(OK, 'c')])
    assert both.message == 'a; b'


def test_bad_monitor_arguments_are_refused():
    with pytest.raises(ValueError):
        StreamMonitor('x', timeout_s=0.0)


def test_clock_watch_reports_a_jump_back_once():
    from follower_nav.clock import ClockWatch
    watch = ClockWatch()
    assert [watch.jumped_back(t) for t in (1.0, 2.0, 1.99, 2.5)] == [0.0, 0.0, 0.0, 0.0]   # 10 ms: noise
    assert watch.jumped_back(0.5) == 2.0
    assert watch.jumped_back(0.6) == 0.0


def test_newest_stamp_drops_duplicates_and_older_messages_then_restarts_after_a_jump_back():
    from follower_nav.clock import NewestStamp
    newest = NewestStamp()
    assert [newest.newer(s, now_s=10.0) for s in (9.0, 9.1, 9.1, 9.05, 9.2)] == [True, True, False, False, True]
    assert newest.skipped == 2
    assert newest.newer(0.0, now_s=10.0)            # unstamped: always taken
    # The clock jumped back to 3 s (a bag played again): the newest (9.2 s) is ahead of it.
    assert newest.newer(2.9, now_s=3.0)
    assert not newest.newer(2.9, now_s=3.0)
    newest.forget()
    assert newest.newer(1.0, now_s=3.0)


def test_newest_stamp_is_moved_only_by_a_message_taken():
    from follower_nav.clock import NewestStamp
    newest = NewestStamp()
    newest.take(5.00)
    assert newest.fresh(5.04, now_s=5.04)        # a malformed scan stamped now: fresh, but not used
    assert newest.fresh(5.02, now_s=5.04)        # so the real one of 20 ms ago still counts
    newest.take(5.02)
    assert not newest.fresh(5.02, now_s=5.06) and newest.skipped == 1
