#!/usr/bin/python3
"""Stop latency as a benchmark: results/bench/safety.json.

The whole stack on the simulator (test/ros/fault_stack.launch: the robot following a target
round the atrium hall at its top speed, 0.6 m/s) and, per fault, --trials trials of:
- an input cut for 1 s (camera, depth, scan, odometry, tf: topic_tools/mux or the simulator's
  camera switch), from the input's last message;
- kill -9 of the detector, the identifier (from the last people message), the controller and,
  in a second launch with the particle-filter localizer, the localizer (from the kill);
the time to the last moving command the base received (the topic the simulator subscribes,
after cmd_vel_mux), to the zero command that followed it, and to the robot standing (true
speed < 0.01 m/s and rad/s), p50/p95/max.
Goals (issue 14): a zero command within 0.3 s of an input's last message, the robot standing
within 0.6 s from 0.6 m/s.
Then --load-minutes of following with two busy processes (`while True`, nice 0: ordinary background
work; the stack and the simulator at --stack-nice, sim.launch's -5 by default) beside the stack
(and as long without): the watchdog stops (STOPPED, 'inputs failed') counted; the goal is none.
With --detector ssd the stack detects with the SSD on the rendered frames instead of the simulated
world's ground-truth boxes (the default): the load phase then measures the vision pipeline that
`make demo` runs; each phase's entry names its detector, and the people's arrival gaps (p50/p95/max)
are recorded with the load phase's stops.
With --stall-sampler FILE the detector runs the stall sampler (src/person_follower/diagnostics/
stall_sampler.py) and appends its records to FILE; each load entry then also gives the detector's
published stamp gaps, the sampler's stalls by cause and, for each gap over 0.3 s, what every
thread of the detector did in it (a measurement of what stalls; the sampler's own cost is in it).
The machine's load average is recorded with every phase: figures from a loaded machine are
provisional. Times are the stack's clock (sim time at 1x).

    bench/bench_safety.py [--trials 20] [--phases inputs,kills,localizer,load] [--load-minutes 5]
                          [--detector ssd] [--stall-sampler FILE] [--stack-nice -5] [--out FILE]

A run of some phases replaces only their figures in --out (each phase records its trials per
fault, wall time and when it finished); the other phases' stay as an earlier run left them.
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'test', 'ros'))
LAUNCH = os.path.join(ROOT, 'test', 'ros', 'fault_stack.launch')
CMD_GOAL_S = 0.3
STANDING_GOAL_S = 0.6
INPUTS = ('camera', 'depth', 'scan', 'odom', 'tf')
KILLS = (('/person_detector', 'people'), ('/target_identifier', 'people'), ('/follower_controller', None))


def loadavg():
    with open('/proc/loadavg') as f:
        return [float(x) for x in f.read().split()[:3]]


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def stats(values):
    values = [v for v in values if v is not None]
    if not values:
        return None
    a = np.asarray(values, dtype=float)
    return {'n': len(values), 'p50': round(float(np.percentile(a, 50)), 3),
            'p95': round(float(np.percentile(a, 95)), 3), 'max': round(float(a.max()), 3)}


class Stack:
    """fault_stack.launch under roslaunch on its own master."""

    def __init__(self, args):
        self.port = free_port()
        os.environ['ROS_MASTER_URI'] = 'http://localhost:%d' % self.port
        logs = os.path.join(ROOT, 'results', 'bench', 'safety_logs')
        os.makedirs(logs, exist_ok=True)
        self.log = open(os.path.join(logs, 'roslaunch_%d.log' % self.port), 'w')
        self.proc = subprocess.Popen(['roslaunch', '-p', str(self.port), LAUNCH] + list(args),
                                     stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def close(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(60)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self.log.close()


def fault_entry(trials):
    cmd = stats([t.cmd_latency_s for t in trials])
    zero = stats([t.zero_cmd_latency_s for t in trials])
    standing = stats([t.standing_latency_s for t in trials])
    entry = {'trials': len(trials), 'to_last_moving_cmd_s': cmd, 'to_zero_cmd_s': zero, 'to_standing_s': standing,
             'stopped': sum(t.standing_s is not None for t in trials),
             'speed_at_fault_mps': stats([t.speed_mps for t in trials]),
             'reference': 'the input\'s last message' if trials and trials[0].last_input_s is not None
             else 'the fault'}
    if zero is not None:      # the zero command after the last moving one, at the base
        entry['zero_cmd_goal_met'] = zero['max'] <= CMD_GOAL_S and zero['n'] == len(trials)
    if standing is not None:
        entry['standing_goal_met'] = standing['max'] <= STANDING_GOAL_S and entry['stopped'] == len(trials)
    return entry


def run_faults(rig, plan, trials_per_fault, results, log):
    """plan: [(name, callable(pids) -> Trial)]; trials interleaved so that load changes hit all faults.
    The nodes' pids are looked up before the wait for speed, so that the fault follows it at once."""
    done = {name: [] for name, _ in plan}
    for i in range(trials_per_fault):
        for name, inject in plan:
            pids = rig.node_pids()
            rig.wait_moving(min_speed_mps=0.55, limit_s=300.0)
            trial = inject(pids)
            done[name].append(trial)
            log('%s #%d: %s' % (name, i + 1, json.dumps(trial.summary())))
            rig.wait_moving(min_speed_mps=0.3, limit_s=300.0)
    for name, trials in done.items():
        results[name] = fault_entry(trials)
        results[name]['trials_detail'] = [t.summary() for t in trials]


def busy_priority():
    """In a busy process (preexec_fn): nice 0, ordinary background work, whatever the observer's."""
    os.setpriority(os.PRIO_PROCESS, 0, 0)


def stamp_gaps(stamps):
    """p50 / p95 / max and the count over 0.3 s of the gaps between consecutive stamps (s)."""
    gaps = np.diff(sorted(stamps)) if len(stamps) > 1 else np.zeros(0)
    if not len(gaps):
        return None
    return {'n': int(len(gaps)), 'p50': round(float(np.percentile(gaps, 50)), 3),
            'p95': round(float(np.percentile(gaps, 95)), 3), 'max': round(float(gaps.max()), 3),
            'over_0.3_s': int((gaps > 0.3).sum())}


def sampler_findings(path, entry, detection_stamps):
    """The stall sampler's records in the entry's sim-time window: stalls by cause, and what the
    detector's threads did in each of its (at most 20) longest published stamp gaps over 0.3 s."""
    from person_follower.diagnostics.stall_sampler import explain_gaps, read_records, stall_summary
    records = read_records(path)
    stamps = sorted(detection_stamps)
    gaps = sorted(((a, b) for a, b in zip(stamps, stamps[1:]) if b - a > 0.3), key=lambda g: g[0] - g[1])[:20]
    return {'summary': stall_summary(records, entry['start_s'], entry['end_s']),
            'detection_gaps_over_0.3_s': explain_gaps(records, sorted(gaps))}


def processes_per_second(timeline, start_s, end_s):
    """Each process's ms on a core and on a run queue per second of wall time over the window."""
    window = timeline.between(start_s, end_s)
    if window is None or window['span_ms'] <= 0.0:
        return None
    per_s = 1e3 / window['span_ms']
    return {name: {'cpu': round(t['cpu'] * per_s, 1), 'run_queue': round(t['run_queue'] * per_s, 1)}
            for name, t in sorted(window['processes'].items())}


def late_people(rig, stop_s, timeline=None):
    """Which stage made the people late at a watchdog stop (sim time stop_s): the first people frame
    that reached the observer after the stop, its stamp and how long after it the frame arrived here,
    and the same frame's detections and depth image (by stamp): the detector's lateness, the depth
    image's, and what the identifier added beyond the later of the two."""
    after = [(t, late) for t, late in rig.latency['people'].between(stop_s - 2.0, stop_s + 5.0) if t + late > stop_s]
    if not after:
        return None
    stamp_s, people_late = min(after, key=lambda x: x[0] + x[1])

    def at(name):
        near = rig.latency[name].between(stamp_s - 1e-3, stamp_s + 1e-3)
        return round(near[0][1], 3) if near else None
    detections, depth = at('detections'), at('depth')
    known = [v for v in (detections, depth) if v is not None]
    return {'stop_s': round(stop_s, 3), 'people_stamp_s': round(stamp_s, 3), 'people_late_s': round(people_late, 3),
            'detections_late_s': detections, 'depth_late_s': depth,
            'identifier_added_s': round(people_late - max(known), 3) if known else None,
            # what each process did from the watchdog's budget before the stop until the late frame came
            'processes_ms': (timeline.between(stop_s - CMD_GOAL_S, max(stop_s, stamp_s + people_late))
                             if timeline else None)}


def pipeline_pids(rig):
    """{node: pid} of the stack's nodes and the simulator (the vision pipeline's first stage)."""
    from xmlrpc.client import ServerProxy
    import rosgraph
    import rospy
    pids = {node.lstrip('/'): pid for node, (_uri, pid) in rig.node_pids().items()}
    try:
        pids['simulator'] = ServerProxy(rig.master.lookupNode('/simulator')).getPid(rospy.get_name())[2]
    except (rosgraph.MasterError, OSError):
        pass
    return pids


def watchdog_stops(rig, minutes, log, busy, sampler_path=''):
    """Follow for `minutes` of sim time with `busy` busy processes; count watchdog stops; with each
    stop, which stage made the people late and what each process did while they were late."""
    # At nice 0, ordinary background work: spawned from this observer (nice -5, FaultRig) they would
    # inherit its raised priority.
    hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass'], preexec_fn=busy_priority)
            for _ in range(busy)]
    timeline = None
    try:
        import rospy
        from person_follower.diagnostics.stall_sampler import ProcessTimeline
        rig.wait_moving(min_speed_mps=0.3, limit_s=300.0)
        timeline = ProcessTimeline(pipeline_pids(rig), rospy.get_time)
        timeline.start()
        load_before = loadavg()
        start_s, wall0 = rospy.get_time(), time.monotonic()
        while rospy.get_time() < start_s + 60.0 * minutes and not rospy.is_shutdown():
            time.sleep(0.5)
        end_s = rospy.get_time()
        time.sleep(0.5)         # the process timeline's next samples close the window
        changes = rig.states.between(start_s, end_s)
        stops, stop_times, previous = [], [], None
        for when_s, (name, reason) in changes:
            if name == 'STOPPED' and previous != 'STOPPED' and reason.startswith('inputs failed'):
                stops.append(reason)
                stop_times.append(when_s)
            previous = name
        moving = [v for _, (v, _) in rig.speed.between(start_s, end_s)]
        # The people's arrivals at the observer (stamp + how late it came), in the minutes followed.
        arrivals = sorted(t + late for t, late in rig.latency['people'].between(start_s, end_s))
        gaps = np.diff(arrivals) if len(arrivals) > 1 else np.zeros(0)
        detection_stamps = [t for t, _late in rig.latency['detections'].between(start_s, end_s)]
        entry = {'busy_processes': busy, 'busy_nice': 0, 'sim_minutes': round((end_s - start_s) / 60.0, 2),
                 'start_s': round(start_s, 3), 'end_s': round(end_s, 3),
                 'wall_minutes': round((time.monotonic() - wall0) / 60.0, 2),
                 'watchdog_stops': len(stops), 'reasons': stops[:20],
                 'mean_speed_mps': round(float(np.mean(moving)), 3) if moving else None,
                 'people_gaps_s': {'n': int(len(gaps)), 'p50': round(float(np.percentile(gaps, 50)), 3),
                                   'p95': round(float(np.percentile(gaps, 95)), 3),
                                   'max': round(float(gaps.max()), 3),
                                   'over_0.3_s': int((gaps > 0.3).sum())} if len(gaps) else None,
                 'detection_stamp_gaps_s': stamp_gaps(detection_stamps),
                 'input_latency_s': rig.latency_summary(start_s, end_s),
                 'late_people_at_stops': [late_people(rig, t, timeline) for t in stop_times[:20]],
                 'processes_ms_per_s': processes_per_second(timeline, start_s, end_s),
                 'loadavg_before': load_before, 'loadavg_after': loadavg()}
        if sampler_path:
            time.sleep(1.5)         # the sampler flushes its file once a second
            entry['stall_sampler'] = sampler_findings(sampler_path, entry, detection_stamps)
        log('load %d busy: %s' % (busy, json.dumps(entry)))
        return entry
    finally:
        if timeline is not None:
            timeline.stop()
        for hog in hogs:
            hog.kill()
            hog.wait()


def wait_for_sim_time(limit_s=120.0):
    """rospy reads /use_sim_time once, at init_node: wait until roslaunch has set it."""
    import rosgraph
    master = rosgraph.Master('/bench_safety_probe')
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        try:
            if master.getParam('/use_sim_time'):
                return
        except (rosgraph.MasterError, OSError):
            pass
        time.sleep(0.5)
    raise RuntimeError('the stack never set /use_sim_time')


def run_phase(phase, args, log):
    """One phase on its own stack and master (rospy allows one node per process): its figures."""
    import rospy
    from fault_harness import FaultRig
    stack = Stack((['localizer:=true'] if phase == 'localizer' else []) +
                  (['detector:=%s' % args.detector] if args.detector else []) +
                  (['stall_sampler:=%s' % os.path.abspath(args.stall_sampler)] if args.stall_sampler else []) +
                  ['nice:=%d' % args.stack_nice])
    result = {'faults': {}, 'phase': {}}
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))     # take the stack down with us
    try:
        wait_for_sim_time()
        rospy.init_node('bench_safety', disable_signals=True)
        rig = FaultRig()
        result['phase']['loadavg_before'] = loadavg()
        result['phase']['detector'] = args.detector or 'ground_truth'
        result['phase']['stack_nice'] = args.stack_nice
        if phase == 'inputs':
            plan = [('%s 1.0 s' % name, lambda pids, n=name: rig.dropout(n, 1.0)) for name in INPUTS]
            run_faults(rig, plan, args.trials, result['faults'], log)
        elif phase == 'kills':
            plan = [('kill -9 %s' % node.lstrip('/'),
                     lambda pids, n=node, i=input_name: rig.kill(n, input_name=i, pids=pids))
                    for node, input_name in KILLS]
            run_faults(rig, plan, args.trials, result['faults'], log)
        elif phase == 'localizer':
            plan = [('kill -9 localizer', lambda pids: rig.kill('/localizer', input_name=None, pids=pids))]
            run_faults(rig, plan, args.trials, result['faults'], log)
        elif phase == 'load':
            result['phase']['followed'] = [watchdog_stops(rig, args.load_minutes, log, busy, args.stall_sampler)
                                           for busy in (0, 2)]
        else:
            raise ValueError('unknown phase %r' % phase)
        result['phase']['loadavg_after'] = loadavg()
        result['phase']['input_latency_s'] = rig.latency_summary()   # arrival at the observer - stamp
    finally:
        stack.close()
    return result


def phase_faults(phase):
    """The names of the faults a phase measures (the keys of safety.json's "faults")."""
    if phase == 'inputs':
        return ['%s 1.0 s' % name for name in INPUTS]
    if phase == 'kills':
        return ['kill -9 %s' % node.lstrip('/') for node, _ in KILLS]
    if phase == 'localizer':
        return ['kill -9 localizer']
    return []


def previous_results(path):
    """safety.json as a run before left it (its other phases' figures are kept), or an empty one."""
    try:
        with open(path) as f:
            out = json.load(f)
    except (OSError, ValueError):
        out = {}
    if not isinstance(out.get('faults'), dict) or not isinstance(out.get('phases'), dict):
        out = {'faults': {}, 'phases': {}}
    out.pop('trials_per_fault', None)        # per phase now (and per fault: trials_detail)
    out.pop('wall_minutes', None)
    return out


def merge_phase(out, phase, result, trials, wall_minutes):
    """Replace the figures of one phase in `out` (safety.json) by a new run's, keeping the others."""
    for name in phase_faults(phase):
        out['faults'].pop(name, None)
    out['faults'].update(result['faults'])
    entry = dict(result['phase'])
    entry.update({'trials_per_fault': trials, 'wall_minutes': round(wall_minutes, 1),
                  'finished': time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())})
    out['phases'][phase] = entry


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--trials', type=int, default=20)
    parser.add_argument('--phases', default='inputs,kills,localizer,load')
    parser.add_argument('--load-minutes', type=float, default=5.0)
    parser.add_argument('--detector', default='', choices=['', 'ground_truth', 'ssd'],
                        help="the stack's detector ('': the simulated world's, ground_truth)")
    parser.add_argument('--stall-sampler', default='',
                        help="the detector runs the stall sampler, appending its records to this file")
    parser.add_argument('--stack-nice', type=int, default=-5,
                        help="niceness of the stack's nodes and the simulator, [-20, 19] (sim.launch's nice; "
                             "the busy processes run at 0)")
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench', 'safety.json'))
    parser.add_argument('--one-phase', help=argparse.SUPPRESS)     # internal: run one phase, write --out
    args = parser.parse_args()
    started = time.monotonic()

    def log(text):
        print('[bench_safety %.0f s] %s' % (time.monotonic() - started, text), flush=True)

    if args.one_phase:
        with open(args.out, 'w') as f:
            json.dump(run_phase(args.one_phase, args, log), f)
        return 0
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    out = previous_results(args.out)
    out.update({'goals': {'zero_cmd_within_s': CMD_GOAL_S, 'standing_within_s_from_0.6_mps': STANDING_GOAL_S,
                          'watchdog_stops_with_two_busy_processes': 0},
                'cpus': os.cpu_count(), 'clock': 'sim time at speed 1.0'})
    for phase in args.phases.split(','):
        part = args.out + '.%s.part' % phase
        phase_started = time.monotonic()
        code = subprocess.call([sys.executable, os.path.abspath(__file__), '--one-phase', phase, '--out', part,
                                '--trials', str(args.trials), '--load-minutes', str(args.load_minutes),
                                '--detector', args.detector, '--stall-sampler', args.stall_sampler,
                                '--stack-nice', str(args.stack_nice)])
        if code != 0 or not os.path.exists(part):
            # A failed phase leaves the figures of its last good run in place, and says so.
            entry = dict(out['phases'].get(phase, {}))
            entry['error'] = 'the run of %s exited with %s; figures (if any) from the run before' % (
                time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime()), code)
            out['phases'][phase] = entry
        else:
            with open(part) as f:
                result = json.load(f)
            os.remove(part)
            merge_phase(out, phase, result, args.trials, (time.monotonic() - phase_started) / 60.0)
        with open(args.out, 'w') as f:
            json.dump(out, f, indent=1)
    log('wrote %s' % args.out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
