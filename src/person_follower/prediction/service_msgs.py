"""The PredictTrajectory service's messages <-> PredictionResult (message types, no rospy).

nodes/trajectory_predictor answers with ``response_from_result`` (and publishes the same path and
poses); nodes/follower_controller turns the answer back into a PredictionResult with
``result_from_response`` and hands it to ``online.to_control_prediction``, the one converter to the
controller's Prediction that the lockstep runner calls on the predictor's result directly. What the
message does not carry is what the round trip loses: float32 confidence and probability, the goal
yaw through a quaternion, and of the hypotheses only their goals (test_prediction_service_msgs.py).
"""
import genpy
import numpy as np
from geometry_msgs.msg import Point, Pose, PoseArray, PoseStamped
from nav_msgs.msg import Path

from follower_nav.ros_msgs import quaternion_to_yaw, yaw_to_quaternion
from person_follower.prediction.result import GoalHypothesis, PredictionResult
from person_follower.srv import PredictTrajectoryResponse


def headings(path_m):
    """Direction of travel at each point of a path (the last step's for the end)."""
    if len(path_m) < 2:
        return np.zeros(max(len(path_m), 1))
    steps = np.diff(path_m, axis=0)
    yaw = np.arctan2(steps[:, 1], steps[:, 0])
    # Held points (no motion) keep the last defined direction.
    moving = np.hypot(steps[:, 0], steps[:, 1]) > 1e-6
    for i in range(1, len(yaw)):
        if not moving[i]:
            yaw[i] = yaw[i - 1]
    return np.append(yaw, yaw[-1])


def path_msg(result, stamp, frame_id):
    """The predicted path, each pose stamped at its predicted time and facing along the path."""
    path = Path()
    path.header.stamp, path.header.frame_id = stamp, frame_id
    for t_s, (x, y), yaw in zip(result.times_s, result.path_m, headings(result.path_m)):
        pose = PoseStamped()
        pose.header.stamp, pose.header.frame_id = genpy.Time.from_sec(max(float(t_s), 0.0)), frame_id
        pose.pose.position = Point(float(x), float(y), 0.0)
        pose.pose.orientation = yaw_to_quaternion(yaw)
        path.poses.append(pose)
    return path


def pose_msg(xy, path_m, stamp, frame_id):
    """A point of the prediction (LPP, goal) facing the way the path ends."""
    pose = PoseStamped()
    pose.header.stamp, pose.header.frame_id = stamp, frame_id
    pose.pose.position = Point(float(xy[0]), float(xy[1]), 0.0)
    pose.pose.orientation = yaw_to_quaternion(headings(path_m)[-1] if len(path_m) else 0.0)
    return pose


def goal_msg(result, stamp, frame_id):
    """The goal; a viewpoint's (goal_yaw_rad set) faces where to look from it."""
    goal = pose_msg(result.goal, result.path_m, stamp, frame_id)
    if result.goal_yaw_rad is not None:
        goal.pose.orientation = yaw_to_quaternion(result.goal_yaw_rad)
    return goal


def hypotheses_msg(result, stamp, frame_id):
    """The ranked goal hypotheses, best first, each facing the way the target walks at its end."""
    hypotheses = PoseArray()
    hypotheses.header.stamp, hypotheses.header.frame_id = stamp, frame_id
    hypotheses.poses = [Pose(position=Point(float(h.goal[0]), float(h.goal[1]), 0.0),
                             orientation=yaw_to_quaternion(headings(h.path_m)[-1]))
                        for h in result.hypotheses]
    return hypotheses


def response_from_result(result, stamp, frame_id):
    """The PredictTrajectory response for a PredictionResult (success or the reason for none)."""
    response = PredictTrajectoryResponse(success=result.success, reason=result.reason)
    if result.success:
        response.path = path_msg(result, stamp, frame_id)
        response.last_predicted_position = pose_msg(result.last_predicted_position, result.path_m, stamp, frame_id)
        response.goal = goal_msg(result, stamp, frame_id)
        response.goal_is_viewpoint = result.goal_yaw_rad is not None
        response.goal_is_secondary = bool(result.goal_is_secondary)
        response.confidence = float(result.confidence)
        response.near_last_seen_probability = float(result.near_last_seen_probability)
        response.hypotheses = hypotheses_msg(result, stamp, frame_id)
    return response


def xy(pose):
    return np.array([pose.position.x, pose.position.y])


def result_from_response(response):
    """The PredictionResult a PredictTrajectory response carries (for ``to_control_prediction``):
    path, LPP, goal (its yaw for a viewpoint), confidence, the hypotheses' goals."""
    if not response.success:
        return PredictionResult.failure(response.reason or 'predictor gave no reason')
    path_m = np.array([xy(p.pose) for p in response.path.poses]).reshape(-1, 2)
    times_s = np.array([p.header.stamp.to_sec() for p in response.path.poses])
    unknown = float('nan')           # what the message does not carry
    hypotheses = [GoalHypothesis(goal=xy(pose), probability=unknown, path_m=np.zeros((0, 2)), length_m=unknown,
                                 heading_agreement=unknown) for pose in response.hypotheses.poses]
    return PredictionResult(
        success=True, reason=response.reason, times_s=times_s, path_m=path_m,
        last_predicted_position=xy(response.last_predicted_position.pose), goal=xy(response.goal.pose),
        goal_is_secondary=response.goal_is_secondary, confidence=response.confidence, hypotheses=hypotheses,
        goal_yaw_rad=quaternion_to_yaw(response.goal.pose.orientation) if response.goal_is_viewpoint else None,
        near_last_seen_probability=response.near_last_seen_probability)
