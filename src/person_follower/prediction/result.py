"""What a trajectory predictor returns: a path, the LPP, the goal, or the reason for none."""
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np


@dataclass
class GoalHypothesis:
    """One place the target may be heading to, with the path there (map-aware predictor)."""
    goal: np.ndarray                 # (2,) map position, m
    probability: float               # in [0, 1]; the hypotheses of one result sum to 1
    path_m: np.ndarray               # (k, 2) from the target's position to goal
    length_m: float                  # walking distance along path_m
    heading_agreement: float         # mean cos of the path direction vs the expected heading, [-1, 1]


@dataclass
class PredictionResult:
    """Outcome of one prediction. With success False only reason is meaningful."""
    success: bool
    reason: str
    model: str = ''
    times_s: np.ndarray = field(default_factory=lambda: np.zeros(0))        # (n,) same clock as the history
    path_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))    # (n, 2) predicted positions
    last_predicted_position: Optional[np.ndarray] = None   # LPP (x_{n-1}, y_{n-1})
    goal: Optional[np.ndarray] = None      # LPP if it is in known free space, else the secondary goal
    goal_is_secondary: bool = False
    confidence: float = 0.0                # [0, 1], see each predictor
    constrained_axis: str = ''             # 'x', 'y' or '' : the coordinate held by eq. 7
    hypotheses: List[GoalHypothesis] = field(default_factory=list)   # ranked, best first
    fitted_m: Optional[np.ndarray] = None  # (k, 2) the regression's values at the history times
    goal_yaw_rad: Optional[float] = None   # look direction at the goal (belief: the viewpoint's), None: any
    near_last_seen_probability: float = 0.0   # belief: mass still near the LOP when the robot gets there
    particles_xy: Optional[np.ndarray] = None      # belief: (N, 2) particle positions now
    particle_weights: Optional[np.ndarray] = None  # belief: (N,) their weights (sum 1)

    @classmethod
    def failure(cls, reason, model=''):
        return cls(success=False, reason=reason, model=model)
