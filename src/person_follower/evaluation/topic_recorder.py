"""An EpisodeRecord filled from ROS messages, for the judge (no rospy import).

nodes/episode_recorder and the rostests subscribe to the topics below and hand each
message to the matching method; ``record`` is then judged by evaluation/judge.py
exactly as a lockstep episode is. The callbacks run on rospy's threads: judge
``snapshot()``, a copy taken under the recorder's lock, never ``record`` itself.

    /sim/ground_truth/robot           nav_msgs/Odometry          robot(msg)            truth
    /sim/ground_truth/people          TruthPeople                people(msg)           truth
    /sim/ground_truth/labelled_boxes  TruthBoxArray              labelled_boxes(msg)   truth
    /sim/collisions                   std_msgs/UInt32            collisions(msg)       truth
    /target_identifier/people         PersonArray                choice(msg)           the stack
    /follower_controller/state        FollowerState              state(msg)            the stack
    /trajectory_predictor/predicted_path  nav_msgs/Path          prediction(msg)       the stack
    /amcl_pose                        PoseWithCovarianceStamped  pose_estimate(msg)    the stack (localizer)

The localizer's amcl_pose is stamped with the scan it filtered, a simulator tick at which
/sim/ground_truth/robot is also published, so the judge compares the two at the same stamp.
"""
import copy
import functools
import math
import threading

from person_follower.evaluation.metrics import EpisodeRecord, LabelledBox


def _locked(method):
    @functools.wraps(method)
    def wrapper(self, *args):
        with self.lock:
            return method(self, *args)
    return wrapper


class TopicRecorder:
    def __init__(self, scenario, strategy='', model='', patience=''):
        self.record = EpisodeRecord(scenario.name, strategy, model, 0, patience)
        if scenario.success is not None:
            self.record.success_center = scenario.success.center
            self.record.success_radius_m = scenario.success.radius_m
        self.robot_xy = None
        self.robot_velocity = (0.0, 0.0)
        self.target_xy = None
        self.state_name = None
        self.goal_xy = None
        self.reasons = []
        self.first_tracking_s = None
        self.lock = threading.Lock()

    def snapshot(self):
        """A copy of the record as it is now, safe to judge while messages keep coming."""
        with self.lock:
            record = copy.copy(self.record)
            record.samples = list(self.record.samples)
            record.choices = list(self.record.choices)
            record.truth_frames = dict(self.record.truth_frames)
            record.transitions = list(self.record.transitions)
            record.goals = list(self.record.goals)
            record.predictions = list(self.record.predictions)
            record.pose_estimates = list(self.record.pose_estimates)
            return record

    # -- truth ---------------------------------------------------------------------------
    @_locked
    def robot(self, msg):
        """True robot pose: one sample of the truth, with the latest true target position."""
        self.robot_xy = (msg.pose.pose.position.x, msg.pose.pose.position.y)
        self.robot_velocity = (msg.twist.twist.linear.x, msg.twist.twist.angular.z)
        self.record.add_sample(msg.header.stamp.to_sec(), self.robot_xy, self.target_xy)

    @_locked
    def people(self, msg):
        if 0 <= msg.target_index < len(msg.people):
            p = msg.people[msg.target_index].position
            self.target_xy = (p.x, p.y)

    @_locked
    def labelled_boxes(self, msg):
        self.record.add_truth_frame(msg.header.stamp.to_sec(), [
            LabelledBox(b.person_id, b.is_target, (b.u_min, b.v_min, b.u_max, b.v_max), b.visible_fraction)
            for b in msg.boxes])

    @_locked
    def collisions(self, msg):
        self.record.collisions = int(msg.data)

    # -- the stack -----------------------------------------------------------------------
    @_locked
    def choice(self, msg):
        """The identifier's PersonArray: its flagged person (box and map position) for this frame."""
        t = msg.header.stamp.to_sec()
        if not 0 <= msg.target_index < len(msg.people):
            self.record.add_choice(t)
            return
        person = msg.people[msg.target_index]
        position = None
        if person.has_position and math.isfinite(person.position.x) and math.isfinite(person.position.y):
            position = (person.position.x, person.position.y)
        self.record.add_choice(t, (person.u_min, person.v_min, person.u_max, person.v_max), position)

    @_locked
    def state(self, msg):
        """FollowerState: transitions, and the goals sent to navigation while in LPP."""
        t = msg.header.stamp.to_sec()
        if msg.state_name != self.state_name:
            previous = self.state_name or 'INIT'
            if self.state_name is not None or msg.state_name != 'INIT':
                self.record.add_transition(t, previous, msg.state_name, msg.reason)
                self.reasons.append(msg.reason)
            if msg.state_name == 'TRACKING' and self.first_tracking_s is None:
                self.first_tracking_s = t
            self.state_name = msg.state_name
            self.goal_xy = None
        if msg.has_goal:
            goal = (msg.goal.x, msg.goal.y)
            if self.goal_xy is None or math.dist(goal, self.goal_xy) > 1e-3:
                self.record.add_goal(t, goal, msg.state_name, msg.reason)
            self.goal_xy = goal
        else:
            self.goal_xy = None

    @_locked
    def prediction(self, msg):
        if msg.poses:
            path = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]
            self.record.predictions.append((msg.header.stamp.to_sec(), path, path[-1]))

    @_locked
    def pose_estimate(self, msg):
        """The localizer's map -> base_link (amcl_pose), judged against the truth at its stamp."""
        p = msg.pose.pose.position
        if math.isfinite(p.x) and math.isfinite(p.y):
            self.record.add_pose_estimate(msg.header.stamp.to_sec(), (p.x, p.y))
