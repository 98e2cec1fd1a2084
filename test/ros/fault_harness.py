"""Fault injection on the whole stack (test/ros/fault_stack.launch) and what it did to the robot.

Used by the fault rostests (test/ros/fault_*.test) and by bench/bench_safety.py. All times are
the stack's clock (sim time) as this node sees it.

    rig = FaultRig()
    rig.wait_moving()                         # TRACKING, the robot at speed
    trial = rig.dropout('scan', 1.0)          # the scan cut for 1 s (topic_tools mux '__none')
    trial.last_input_s, trial.last_moving_cmd_s, trial.standing_s
    trial = rig.kill('person_detector')       # kill -9, then wait until it is back (respawn)

The base's command is read where the base reads it: the topic of type geometry_msgs/Twist the
simulator subscribes (after cmd_vel_mux), timed by its arrival here, on this node's clock like the
kills and cuts it is compared with. (Stamping it at the base instead puts it on the simulator's
clock, a physics step or more ahead of this node's: a command in flight at a kill then counts as
sent after it.) A command is moving when
|v| or |w| exceeds 1e-6; the robot stands when its true speed (/sim/ground_truth/robot) is under
0.01 m/s and 0.01 rad/s, timed by that message's stamp; the inputs' messages are timed by their
own stamps too, so that a starved observer does not move them. The observer raises its own
priority (nice -5, where allowed) for the same reason.
"""
import bisect
import math
import os
import signal
import struct
import threading
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional
from xmlrpc.client import ServerProxy

import numpy as np
import rosgraph
import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool
from topic_tools.srv import MuxSelect

from person_follower.msg import FollowerState, PersonArray, TruthPeople

STANDING_MPS = 0.01
# A failure's diagnosis: the recovery states, and what counts as the target in front of the camera
# (config/simulator.yaml camera_hfov_deg 60, and a range within which the identifier can tell them).
RECOVERY_STATES = ('LOP', 'LPP', 'SEARCHING')
CAMERA_HALF_FOV_DEG = 30.0
CAMERA_RANGE_M = 6.0
STANDING_RADPS = 0.01
MOVING_CMD = 1e-6
# The true speed (/sim/ground_truth/robot) comes every physics step or so; a held stretch must have a
# sample this close to its start (s).
SPEED_SAMPLE_GAP_S = 0.1
# A killed node's messages still in flight arrive within this (s); its respawn (respawn_delay 1 s,
# then its start-up) comes later: a ~state arriving after it is the new process's.
RESPAWN_MIN_S = 0.5
# input name -> (topic the stack reads, mux node or None for the simulator's camera switch, topic it passes)
INPUTS = {
    'camera': ('/camera/rgb/image_raw', None, None),
    'depth': ('/faulty/camera/depth_registered/image_raw', 'mux_depth', '/camera/depth_registered/image_raw'),
    'scan': ('/faulty/scan', 'mux_scan', '/scan'),
    'odom': ('/faulty/odom', 'mux_odom', '/odom'),
    'tf': ('/faulty/tf', 'mux_tf', '/tf'),
}
STACK_NODES = ('/person_detector', '/target_identifier', '/trajectory_predictor', '/map_server', '/move_base',
               '/follower_controller', '/cmd_vel_mux', '/localizer', '/diagnostic_aggregator')


class Series:
    """(time, value) samples in time order, thread-safe."""

    def __init__(self):
        self.t: List[float] = []
        self.v: List[object] = []
        self.lock = threading.Lock()

    def add(self, t, value=None):
        with self.lock:
            if self.t and t < self.t[-1] - 1.0:    # a clock that jumped back: start again
                self.t, self.v = [], []
            i = bisect.bisect_right(self.t, t)      # stamps may come a little out of order
            self.t.insert(i, t)
            self.v.insert(i, value)

    def between(self, start, end):
        with self.lock:
            i, j = bisect.bisect_right(self.t, start), bisect.bisect_right(self.t, end)
            return list(zip(self.t[i:j], self.v[i:j]))

    def last_before(self, when):
        with self.lock:
            i = bisect.bisect_right(self.t, when)
            return (self.t[i - 1], self.v[i - 1]) if i else None


class Command(tuple):
    """A command to the base as the observer got it: (v, w), with .mono its arrival on the wall clock
    (time.monotonic), which orders it against a kill made in the same tick of the observer's clock."""

    def __new__(cls, v, w, mono):
        command = super().__new__(cls, (v, w))
        command.mono = mono
        return command


@dataclass
class Trial:
    """One fault and what followed it (times on the stack's clock, s)."""
    fault: str
    start_s: float                    # the fault injected (cut, or kill -9)
    end_s: float                      # the fault over (input back, killed node registered again)
    speed_mps: float                  # the robot's true speed at the fault (by stamp)
    last_input_s: Optional[float]     # last message of the input that stopped
    last_moving_cmd_s: Optional[float] = None   # last moving command to the base in (fault, end]
    zero_cmd_s: Optional[float] = None          # the first zero command after it (or after the reference)
    standing_s: Optional[float] = None          # first time the robot stood in (fault, end]
    braking_from_mps: float = 0.0               # its highest true speed from the reference to standing
    states: List[str] = field(default_factory=list)
    extra: Dict[str, object] = field(default_factory=dict)
    start_mono: Optional[float] = None          # the fault on the wall clock (time.monotonic), for a kill

    @property
    def reference_s(self):
        return self.last_input_s if self.last_input_s is not None else self.start_s

    @property
    def cmd_latency_s(self):
        """From the input's last message to the last moving command (0 if it was the last)."""
        if self.last_moving_cmd_s is None:
            return 0.0
        return max(0.0, self.last_moving_cmd_s - self.reference_s)

    @property
    def zero_cmd_latency_s(self):
        """From the input's last message to the zero command that followed the last moving one."""
        return None if self.zero_cmd_s is None else max(0.0, self.zero_cmd_s - self.reference_s)

    @property
    def standing_latency_s(self):
        return None if self.standing_s is None else self.standing_s - self.reference_s

    def summary(self):
        return {'fault': self.fault, 'speed_mps': round(self.speed_mps, 3),
                'braking_from_mps': round(self.braking_from_mps, 3),
                'to_last_moving_cmd_s': round(self.cmd_latency_s, 3),
                'to_zero_cmd_s': None if self.zero_cmd_s is None else round(self.zero_cmd_latency_s, 3),
                'to_standing_s': None if self.standing_s is None else round(self.standing_latency_s, 3),
                'states': self.states, **self.extra}


class FaultRig:
    def __init__(self, name='fault_rig'):
        if not rospy.core.is_initialized():
            rospy.init_node(name)
        try:
            os.nice(-5)
        except OSError:
            pass
        self.master = rosgraph.Master(rospy.get_name())
        self.cmd = Series()
        self.speed = Series()
        self.states = Series()
        self.people = Series()
        self.people_seen = Series()     # (people in the frame, best identity score, ambiguous) by stamp
        self.truth = Series()           # (robot x, y, yaw, target x, y) by stamp, for a failure's diagnosis
        self.robot_pose = None
        self.arrivals = {name: Series() for name in INPUTS}
        # arrival - stamp (s), by stamp; 'detections': the detector's output, 'people': the identifier's
        self.latency = {name: Series() for name in list(INPUTS) + ['detections', 'people']}
        self.base_topic = self.wait_base_topic()
        rospy.Subscriber(self.base_topic, Twist, self.on_cmd, queue_size=100)
        rospy.Subscriber('/sim/ground_truth/robot', Odometry, self.on_robot, queue_size=100)
        rospy.Subscriber('/follower_controller/state', FollowerState, self.on_state, queue_size=100)
        rospy.Subscriber('/sim/ground_truth/people', TruthPeople, self.on_truth_people, queue_size=10)
        rospy.Subscriber('/target_identifier/people', PersonArray, self.on_people, queue_size=100)
        rospy.Subscriber('/person_detector/detections', PersonArray, self.on_detections, queue_size=100)
        for input_name, (topic, _, _) in INPUTS.items():
            rospy.Subscriber(topic, rospy.AnyMsg, self.on_input, callback_args=input_name, queue_size=100)
        self.camera_pub = rospy.Publisher('/sim/camera_enabled', Bool, queue_size=1, latch=True)
        self.selects = {}       # input -> persistent proxy of its mux's select, made at the first cut

    # -- what the stack did ---------------------------------------------------------------
    def wait_base_topic(self, limit_s=120.0):
        """The Twist topic the simulator subscribes: what the base receives."""
        deadline = time.monotonic() + limit_s
        while time.monotonic() < deadline:
            _, subscribers, _ = self.master.getSystemState()
            types = dict(self.master.getTopicTypes())
            for topic, nodes in subscribers:
                if '/simulator' in nodes and types.get(topic) == 'geometry_msgs/Twist':
                    return topic
            time.sleep(0.5)
        raise RuntimeError('the simulator subscribes no geometry_msgs/Twist topic')

    def on_cmd(self, msg):
        self.cmd.add(rospy.get_time(), Command(msg.linear.x, msg.angular.z, time.monotonic()))

    def on_robot(self, msg):
        self.speed.add(msg.header.stamp.to_sec(), (msg.twist.twist.linear.x, msg.twist.twist.angular.z))
        q = msg.pose.pose.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        self.robot_pose = (msg.pose.pose.position.x, msg.pose.pose.position.y, yaw)

    def on_truth_people(self, msg):
        robot = self.robot_pose
        if robot is None or not 0 <= msg.target_index < len(msg.people):
            return
        target = msg.people[msg.target_index].position
        self.truth.add(msg.header.stamp.to_sec(), robot + (target.x, target.y))

    def diagnosis(self):
        """Why the follower is not tracking, in one line for a failure's message (CI prints only its
        start): the last state changes with their reasons, when the identifier last flagged
        the target, and where the true target is from the robot (distance, bearing)."""
        now = rospy.get_time()
        samples = self.states.between(-math.inf, now)
        # The last changes, however long ago (a state held for the whole wait says why it was entered).
        changes = ['%.1f s: %s (%s)' % (t, name, reason) for i, (t, (name, reason)) in enumerate(samples)
                   if i == 0 or samples[i - 1][1][0] != name][-4:]
        flagged = [t for t, seen in self.people.between(-math.inf, now) if seen]
        frames = self.people.between(now - 5.0, now)
        parts = ['now %.1f s, the last state changes: %s' % (now, changes),
                 'target last flagged %s' % ('%.1f s ago' % (now - flagged[-1]) if flagged else 'never'),
                 '%d people frames, %d detector frames (stamps) in the last 5 s'
                 % (len(frames), len(self.latency['detections'].between(now - 5.0, now)))]
        last = self.truth.last_before(math.inf)
        if last is not None:
            rx, ry, _tx, _ty, distance, bearing = self._relative(last[1])
            parts.append('robot at (%.1f, %.1f), true target %.2f m away at bearing %+.0f deg'
                         % (rx, ry, distance, bearing))
        recovery = [t for i, (t, (name, _)) in enumerate(samples) if name in RECOVERY_STATES
                    and (i == 0 or samples[i - 1][1][0] not in RECOVERY_STATES)]
        if recovery:
            parts.append(self.recovery_diagnosis(recovery[-1], now))
        return '; '.join(parts)

    def recovery_diagnosis(self, start_s, end_s):
        """What the last recovery (LOP, LPP, SEARCHING from start_s on) saw: how far the robot turned,
        how long the true target was in front of the camera (within CAMERA_HALF_FOV_DEG and
        CAMERA_RANGE_M), and the identifier's frames with anyone, their best identity score and the
        ambiguous ones: a search that never faced the target is told from a refused re-identification."""
        truth = self.truth.between(start_s, end_s)
        yaws = np.unwrap([v[2] for _, v in truth]) if truth else np.zeros(1)
        in_view = [t for t, v in truth if abs(self._relative(v)[5]) <= CAMERA_HALF_FOV_DEG
                   and self._relative(v)[4] <= CAMERA_RANGE_M]
        view_s = sum(b - a for a, b in zip(in_view, in_view[1:]) if b - a < 0.5)
        seen = self.people_seen.between(start_s, end_s)
        with_people = [v for _, v in seen if v[0]]
        scores = [v[1] for v in with_people if math.isfinite(v[1])]
        return ('since %.1f s (the last recovery): the robot turned %.0f deg (yaw %.0f..%.0f), the true target in '
                'front of the camera for %.1f s; %d of %d people frames with anyone, best identity score %s, '
                '%d ambiguous'
                % (start_s, math.degrees(np.ptp(yaws)), math.degrees(yaws.min()), math.degrees(yaws.max()),
                   view_s, len(with_people), len(seen), '%.2f' % max(scores) if scores else 'none',
                   sum(1 for _, v in seen if v[2])))

    def on_state(self, msg):
        self.states.add(rospy.get_time(), (msg.state_name, msg.reason))

    def on_people(self, msg):
        now = rospy.get_time()
        stamp_s = msg.header.stamp.to_sec() or now
        self.people.add(stamp_s, msg.target_index >= 0)
        scores = [p.identity_score for p in msg.people if math.isfinite(p.identity_score)]
        self.people_seen.add(stamp_s, (len(msg.people), max(scores) if scores else math.nan, msg.target_ambiguous))
        self.latency['people'].add(stamp_s, now - stamp_s)

    def on_detections(self, msg):
        now = rospy.get_time()
        stamp_s = msg.header.stamp.to_sec() or now
        self.latency['detections'].add(stamp_s, now - stamp_s)

    def people_trace(self, start_s, end_s):
        """The vision pipeline between start_s and end_s (stamps), for a failure's report: each people
        frame as [stamp from start_s, with the target (1/0), its latency here], and each detection
        frame as [stamp from start_s, its latency] (s): which stage fell behind, or lost the target."""
        latency = dict(self.latency['people'].between(start_s, end_s))
        people = [[round(t - start_s, 3), int(bool(seen)), round(latency.get(t, math.nan), 3)]
                  for t, seen in self.people.between(start_s, end_s)]
        detections = [[round(t - start_s, 3), round(v, 3)]
                      for t, v in self.latency['detections'].between(start_s, end_s)]
        # Where the robot and the true target were (x, y, and the target's distance and bearing from
        # the robot): a loss at a corner of the loop (the target leaving the image) is told from one
        # the fault made.
        where = [[round(t - start_s, 2)] + self._relative(v) for t, v in self.truth.between(start_s, end_s)][::10]
        return {'people': people, 'detections': detections, 'robot_target': where}

    @staticmethod
    def _relative(sample):
        """[robot x, y, target x, y, distance m, bearing deg] of a truth sample."""
        rx, ry, yaw, tx, ty = sample
        heading = math.atan2(ty - ry, tx - rx) - yaw
        return [round(rx, 2), round(ry, 2), round(tx, 2), round(ty, 2), round(math.hypot(tx - rx, ty - ry), 2),
                round(math.degrees(math.atan2(math.sin(heading), math.cos(heading))))]

    def on_input(self, msg, name):
        """Timed by the message's own stamp, read from its bytes (images are not deserialized)."""
        offset = 8 if name == 'tf' else 4          # tf2_msgs/TFMessage: the first transform's header
        try:
            secs, nsecs = struct.unpack_from('<II', msg._buff, offset)
            stamp_s = secs + 1e-9 * nsecs
        except struct.error:
            stamp_s = rospy.get_time()
        self.arrivals[name].add(stamp_s)
        self.latency[name].add(stamp_s, rospy.get_time() - stamp_s)

    def latency_summary(self, start_s=-math.inf, end_s=math.inf):
        """{input: {p50, p95, max}} of arrival here minus stamp (s), of the data stamped in (start_s,
        end_s] (default: so far): how far behind its data each input reaches the stack (for people,
        the vision pipeline's latency)."""
        out = {}
        for name, series in self.latency.items():
            values = sorted(v for _, v in series.between(start_s, end_s))
            if values:
                out[name] = {'n': len(values), 'p50': round(values[len(values) // 2], 3),
                             'p95': round(values[int(0.95 * (len(values) - 1))], 3), 'max': round(values[-1], 3)}
        return out

    def state(self):
        last = self.states.last_before(math.inf)
        return last[1][0] if last else ''

    def robot_speed(self, when=math.inf):
        """The robot's true (v, w) at `when` on the stack's clock, by stamp (default: the latest)."""
        last = self.speed.last_before(when)
        return last[1] if last else (0.0, 0.0)

    # -- waiting ----------------------------------------------------------------------------
    def sleep(self, sim_s):
        """Sleep on the stack's clock (sim time), also when the clock is slower than the wall."""
        rospy.sleep(sim_s)

    def moving_held(self, min_speed_mps=0.45, hold_s=0.5, after_s=None, now=None):
        """Whether the follower has tracked (every ~state TRACKING) with the robot at min_speed_mps or
        more (every true-speed sample) for the last hold_s up to `now`, that stretch starting no
        earlier than after_s (e.g. the end of a fault: the robot at speed again after it)."""
        now = rospy.get_time() if now is None else now
        start = now - hold_s
        if after_s is not None and start < after_s:
            return False
        speeds = self.speed.between(start, now)
        if not speeds or speeds[0][0] > start + SPEED_SAMPLE_GAP_S or \
                any(v < min_speed_mps for _, (v, _) in speeds):
            return False
        before = self.states.last_before(start)
        return before is not None and before[1][0] == 'TRACKING' and \
            all(name == 'TRACKING' for _, (name, _) in self.states.between(start, now))

    def wait_moving(self, min_speed_mps=0.45, hold_s=0.5, limit_s=300.0, after_s=None):
        """Until the follower tracks and the robot has driven at min_speed_mps or more for hold_s
        (moving_held). The stretch may have begun before the call (after_s: not before that time):
        a robot already at speed for hold_s is not made to hold it again (0.5 s saved per wait)."""
        deadline = time.monotonic() + limit_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if self.moving_held(min_speed_mps, hold_s, after_s):
                return self.robot_speed()[0]
            time.sleep(0.02)
        raise AssertionError('the robot never tracked at %.2f m/s within %.0f s (state %s, speed %.2f; %s)'
                             % (min_speed_mps, limit_s, self.state(), self.robot_speed()[0],
                                self.diagnosis()))

    def wait_state(self, names, limit_s=120.0):
        deadline = time.monotonic() + limit_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if self.state() in names:
                return True
            time.sleep(0.05)
        return False

    # -- faults -----------------------------------------------------------------------------
    def cut(self, name, off):
        """Cut input `name` (off=True) or pass it again."""
        _, mux, passed = INPUTS[name]
        if mux is None:
            self.camera_pub.publish(Bool(not off))
            return
        self.select(name)('__none' if off else passed)

    def select(self, name):
        """The persistent proxy of input `name`'s mux select, connected at its first use (the muxes
        are there only without shift:=true)."""
        if name not in self.selects:
            mux = INPUTS[name][1]
            rospy.wait_for_service('/%s/select' % mux, timeout=120.0)
            self.selects[name] = rospy.ServiceProxy('/%s/select' % mux, MuxSelect, persistent=True)
        return self.selects[name]

    def dropout(self, name, duration_s):
        if INPUTS[name][1] is not None:
            self.select(name)           # connected before the fault, not between it and the cut
        start_s = rospy.get_time()
        self.cut(name, True)
        self.sleep(duration_s)
        self.cut(name, False)
        end_s = rospy.get_time()
        # Until the input's first message after the cut (at most 0.5 s: the fixed wait this was; the
        # analysis ends there) and one step of the clock more: the commands of that tick are in.
        while rospy.get_time() < end_s + 0.5 and not rospy.is_shutdown() and \
                not self.arrivals[name].between(end_s, math.inf):
            time.sleep(0.01)
        self.sleep(0.05)
        # The input's last message: the one before the longest gap in its arrivals (the cut takes
        # effect when the mux's service call returns, a little after start_s). The fault is over
        # at the first message after the gap: from then on the stack may drive again, and it can
        # do so before this observer reads end_s (its own delay), which must not count as a
        # moving command during the fault.
        times = [t for t, _ in self.arrivals[name].between(start_s - 0.5, end_s + 0.5)]
        gaps = [(b - a, a, b) for a, b in zip(times, times[1:])]
        gap_s, last_s, back_s = max(gaps) if gaps else (0.0, None, None)
        # (Strictly before it: a command recorded at the same clock tick answers the message.)
        trial = Trial('%s %.1f s' % (name, duration_s), start_s, min(end_s, back_s - 1e-6) if back_s else end_s,
                      self.robot_speed(start_s)[0], last_s, extra={'gap_s': round(gap_s, 3)})
        return self.analyse(trial)

    def node_pids(self):
        """{node: (uri, pid)} of the stack's running nodes."""
        pids = {}
        for node in STACK_NODES:
            try:
                uri = self.master.lookupNode(node)
                pids[node] = (uri, ServerProxy(uri).getPid(rospy.get_name())[2])
            except (rosgraph.MasterError, OSError):
                continue
        return pids

    def restarted(self, before, recheck_s=5.0):
        """The nodes of `before` (from node_pids()) that died since: running under another pid, or
        not answering for recheck_s of wall time. A node that misses one lookup under load (its
        XML-RPC server busy, a refused connection) and then answers with the same pid did not die."""
        deadline = time.monotonic() + recheck_s
        while True:
            after = self.node_pids()
            moved = sorted(n for n in before if n in after and after[n] != before[n])
            missing = sorted(n for n in before if n not in after)
            if moved or not missing or time.monotonic() >= deadline:
                return sorted(moved + missing)
            time.sleep(0.5)

    def kill(self, node, back_limit_s=120.0, input_name='people', pids=None):
        """kill -9 `node`; wait until a new process registers under its name (respawn).

        `pids` (from node_pids(), taken before the robot got to speed) saves looking the nodes up
        between the wait and the kill: under load that takes long enough for the robot to slow.
        """
        if pids is None or node not in pids:
            # Not in the lookup made before the wait (it missed that one lookup under load, its
            # XML-RPC server busy, as restarted() allows for): look it up now.
            pids = self.node_pids()
        if node not in pids:
            raise RuntimeError('%s is not running (not registered with the master)' % node)
        uri, pid = pids[node]
        start_s, start_mono = rospy.get_time(), time.monotonic()
        os.kill(pid, signal.SIGKILL)
        deadline = time.monotonic() + back_limit_s
        back = None
        while time.monotonic() < deadline and not rospy.is_shutdown():
            now = self.node_pids().get(node)
            if now is not None and now[1] != pid:
                back = now
                break
            time.sleep(0.2)
        end_s = rospy.get_time()
        if node == '/follower_controller':
            # The respawned controller is back at its first ~state (it publishes one every cycle, from
            # INIT on, before any command); this observer may see it registered seconds later under
            # load, and its commands in between are not the dead one's: counted, its first moving
            # command became 'the last moving command' and the zero before it was missed
            # (session 9's controller-kill trial without a zero command; 5.2 s in session 10).
            back_states = [t for t, _ in self.states.between(start_s + RESPAWN_MIN_S, end_s)]
            if back_states:
                end_s = min(end_s, back_states[0] - 1e-6)
        series = None if input_name is None else self.people if input_name == 'people' else self.arrivals[input_name]
        last = series.last_before(start_s + 0.05) if series is not None else None
        if last is not None:
            # As for a drop-out, the fault is over when the input comes back: the follower may
            # drive again before this observer sees the respawned node registered.
            times = [t for t, _ in series.between(last[0] - 0.5, end_s)]
            gaps = [(b - a, b) for a, b in zip(times, times[1:]) if b > start_s]
            end_s = min(end_s, max(gaps)[1] - 1e-6) if gaps else end_s
        trial = Trial('kill -9 %s' % node.lstrip('/'), start_s, end_s, self.robot_speed(start_s)[0],
                      last[0] if last else None,
                      extra={'respawned': back is not None}, start_mono=start_mono)
        return self.analyse(trial, reference_is_fault=input_name is None)

    def analyse(self, trial, reference_is_fault=False):
        if reference_is_fault:
            trial.last_input_s = None
        ref = trial.reference_s
        commands = self.cmd.between(ref, trial.end_s)
        if reference_is_fault and trial.start_mono is not None:
            # A command recorded at the kill's own time on this node's clock (sim time in 0.02 s
            # steps, its /clock late under load: the killed controller's last command and the mux's
            # zero a few ms after the kill often share it) came after the kill if it arrived after it
            # on the wall clock. 'Strictly after the kill's time' missed the mux's zero (2 of 5
            # controller kills with it, session 14; the robot standing at 0.40-0.46 s).
            commands = [(t, c) for t, c in self.cmd.between(ref - 1e-6, ref)
                        if getattr(c, 'mono', -math.inf) >= trial.start_mono] + commands
        moving = [i for i, (t, (v, w)) in enumerate(commands) if abs(v) > MOVING_CMD or abs(w) > MOVING_CMD]
        trial.last_moving_cmd_s = commands[moving[-1]][0] if moving else None
        # The zero after the last moving command in the order they arrived: on this node's clock
        # (sim time, 0.02 s steps, late under load) the two often share one time, and 'later than'
        # missed a zero that the mux sent in the same tick (the robot stood at 0.42 s, no zero).
        after = moving[-1] + 1 if moving else 0
        zeros = [t for t, (v, w) in commands[after:] if abs(v) <= MOVING_CMD and abs(w) <= MOVING_CMD]
        trial.zero_cmd_s = zeros[0] if zeros else None
        standing = [t for t, (v, w) in self.speed.between(ref, trial.end_s)
                    if abs(v) < STANDING_MPS and abs(w) < STANDING_RADPS]
        trial.standing_s = standing[0] if standing else None
        # The speed the base brakes from once the moving commands stop: the robot may still speed up
        # after the fault (a command in flight), so the highest true speed up to standing, by stamp.
        speeds = [abs(v) for _, (v, _) in self.speed.between(ref - 0.05, trial.standing_s or trial.end_s)]
        trial.braking_from_mps = max(speeds + [abs(trial.speed_mps)])
        trial.states = _transitions(self.states.between(trial.start_s - 0.5, trial.end_s))
        return trial


def _transitions(samples):
    """The state changes in a window of FollowerState samples: ['STOPPED (inputs failed: ...)', ...]."""
    out, previous = [], None
    for _, (name, reason) in samples:
        if name != previous:
            out.append('%s (%s)' % (name, reason))
            previous = name
    return out[1:] if out else out


# -- malformed, duplicated and out-of-order messages -------------------------------------------
def _image(encoding, width, height, step, data):
    from sensor_msgs.msg import Image
    return Image(encoding=encoding, width=width, height=height, step=step, data=data)


def malformed_messages():
    """{kind: (topic, message type, [messages])}: what a broken driver or a bad bag might send."""
    import numpy as np
    from sensor_msgs.msg import CameraInfo, Image, LaserScan
    from tf2_msgs.msg import TFMessage
    from geometry_msgs.msg import TransformStamped
    nan = float('nan')
    rgb = '/camera/rgb/image_raw'
    depth = '/faulty/camera/depth_registered/image_raw'
    odom_nan = Odometry()
    odom_nan.header.frame_id, odom_nan.child_frame_id = 'odom', 'base_link'
    odom_nan.pose.pose.position.x = odom_nan.twist.twist.linear.x = nan
    odom_nan.pose.pose.orientation.w = nan
    tf_nan = TransformStamped()
    tf_nan.header.frame_id, tf_nan.child_frame_id = 'odom', 'base_link'
    tf_nan.transform.translation.x = nan
    tf_nan.transform.rotation.w = 1.0
    people_nan = PersonArray(target_index=0, image_width=640, image_height=480)
    from person_follower.msg import Person
    people_nan.header.frame_id = 'map'
    people_nan.people = [Person(center_u=nan, box_area_px=nan, has_position=True, distance_m=nan)]
    people_out = PersonArray(target_index=7, image_width=640, image_height=480)
    people_out.header.frame_id = 'map'
    return {
        'truncated image': (rgb, Image, [_image('bgr8', 640, 480, 1920, bytes(100))]),
        'unknown encoding': (rgb, Image, [_image('yuv422', 640, 480, 1280, bytes(640 * 480 * 2))]),
        'empty image': (rgb, Image, [_image('bgr8', 0, 0, 0, b'')]),
        'NaN depth': (depth, Image, [_image('32FC1', 640, 480, 2560,
                                            np.full((480, 640), np.nan, np.float32).tobytes())]),
        'huge depth': (depth, Image, [_image('32FC1', 640, 480, 2560,
                                             np.full((480, 640), 1e30, np.float32).tobytes())]),
        'truncated depth': (depth, Image, [_image('16UC1', 640, 480, 1280, bytes(64))]),
        'bad camera_info': ('/camera/rgb/camera_info', CameraInfo, [CameraInfo(width=640, height=480)]),
        'NaN scan': ('/faulty/scan', LaserScan, [LaserScan(angle_min=-math.pi, angle_increment=nan,
                                                           range_min=0.1, range_max=8.0, ranges=[nan] * 360)]),
        'empty scan': ('/faulty/scan', LaserScan, [LaserScan(range_min=0.1, range_max=8.0, ranges=[])]),
        'NaN odometry': ('/faulty/odom', Odometry, [odom_nan]),
        'NaN tf': ('/faulty/tf', TFMessage, [TFMessage(transforms=[tf_nan])]),
        'NaN people': ('/target_identifier/people', PersonArray, [people_nan]),
        'target index out of range': ('/target_identifier/people', PersonArray, [people_out]),
    }


class Burster:
    """Publishes bursts of extra messages on the stack's inputs, beside the real publishers."""

    def __init__(self):
        self.pubs = {}

    def pub(self, topic, kind):
        if topic not in self.pubs:
            self.prepare([(topic, kind)])
        return self.pubs[topic]

    def prepare(self, topics):
        """Publishers for [(topic, kind)], made together: then 1 s for the stack's subscribers to
        connect to them all (one wait, not one per topic)."""
        new = [(t, k) for t, k in dict(topics).items() if t not in self.pubs]
        for topic, kind in new:
            self.pubs[topic] = rospy.Publisher(topic, kind, queue_size=50)
        if new:
            time.sleep(1.0)                     # let the stack's subscribers connect

    def burst(self, topic, kind, messages, count=25, period_s=0.04, stamp=True):
        """`count` messages, one every period_s (wall), stamped now on the stack's clock."""
        pub = self.pub(topic, kind)
        for i in range(count):
            msg = messages[i % len(messages)]
            if stamp:
                if hasattr(msg, 'header'):
                    msg.header.stamp = rospy.Time.now()
                for t in getattr(msg, 'transforms', ()):
                    t.header.stamp = rospy.Time.now()
            pub.publish(msg)
            time.sleep(period_s)


class Recorder:
    """Keeps the latest real messages of a topic, to play them again duplicated or out of order."""

    def __init__(self, topic, kind, keep=10):
        self.topic, self.kind = topic, kind
        self.msgs = []
        self.keep = keep
        self.lock = threading.Lock()
        rospy.Subscriber(topic, kind, self.on_msg, queue_size=10, buff_size=2 ** 24)

    def on_msg(self, msg):
        with self.lock:
            self.msgs = (self.msgs + [msg])[-self.keep:]

    def replay(self, burster, out_topic, order='duplicated', count=25, period_s=0.04):
        """'duplicated': the latest message again and again; 'reversed': the kept ones newest first."""
        with self.lock:
            msgs = list(self.msgs)
        if not msgs:
            raise AssertionError('no message recorded on %s' % self.topic)
        sequence = [msgs[-1]] * count if order == 'duplicated' else (msgs[::-1] * count)[:count]
        burster.burst(out_topic, self.kind, sequence, count, period_s, stamp=False)
