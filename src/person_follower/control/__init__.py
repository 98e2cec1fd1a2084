"""Follower control (Section 3.6): state machine, control laws, recovery strategies, safety.

The public API for the ROS node and the lockstep runner:
`FollowerController`, `ControllerConfig` and the data types in `interfaces`.
"""
from person_follower.control.controller import ControllerConfig, FollowerController  # noqa: F401
from person_follower.control.interfaces import (ControlOutput, NavFeedback, NavGoal, NavStatus,  # noqa: F401
                                                PeopleFrame, Prediction, RobotPose, Scan, State,
                                                TargetObservation, Transition)
from person_follower.control.strategies import STRATEGIES  # noqa: F401
