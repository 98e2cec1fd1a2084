"""The state machine of Figure 7 (Section 3.6): its states, its legal edges, its log.

The paper's edges:
    INIT -> TRACKING             the target is identified for the first time
    TRACKING -> LOP              the target is lost (first recovery attempt)
    LOP -> LPP                   not found at the LOP (second attempt)
    LOP -> SEARCHING             last observed distance under 1 m, or (lop_search) not found at the LOP
    LPP -> SEARCHING             not found at the LPP (final attempt)
    LOP/LPP/SEARCHING -> TRACKING  the target is re-identified
Ours, past the figure:
    TRACKING -> LPP              `predictive` / `map_aware`: a confident prediction skips the LOP
    LPP -> LPP                   `map_aware`: on to the next ranked goal hypothesis
    any -> STOPPED               searching timed out, or stale inputs / no pose (degraded)
    STOPPED -> TRACKING          the target is re-identified with fresh inputs
    STOPPED -> TRACKING/LOP/LPP/SEARCHING  inputs fresh again after a watchdog stop: the
                                 interrupted state resumes (a respawned node, a load spike)
    INIT -> SEARCHING            a restarted controller (respawn) whose target, already acquired,
                                 is not in view
Which edge is taken when is decided by `FollowerController` and the recovery strategy;
this class only refuses an edge that is not in the list, so a bug cannot invent one.
"""
from typing import Dict, FrozenSet, List

from person_follower.control.interfaces import State, Transition

PAPER_EDGES: Dict[State, FrozenSet[State]] = {
    State.INIT: frozenset({State.TRACKING}),
    State.TRACKING: frozenset({State.LOP}),
    State.LOP: frozenset({State.LPP, State.SEARCHING, State.TRACKING}),
    State.LPP: frozenset({State.SEARCHING, State.TRACKING}),
    State.SEARCHING: frozenset({State.TRACKING}),
    State.STOPPED: frozenset(),
}
EXTENSION_EDGES: Dict[State, FrozenSet[State]] = {
    State.INIT: frozenset({State.SEARCHING}),
    State.TRACKING: frozenset({State.LPP, State.STOPPED}),
    State.LOP: frozenset({State.STOPPED}),
    State.LPP: frozenset({State.LPP, State.STOPPED}),
    State.SEARCHING: frozenset({State.STOPPED}),
    State.STOPPED: frozenset({State.TRACKING, State.LOP, State.LPP, State.SEARCHING}),
}
ALLOWED_EDGES: Dict[State, FrozenSet[State]] = {
    s: PAPER_EDGES[s] | EXTENSION_EDGES[s] for s in State}


class IllegalTransition(ValueError):
    """An edge that Figure 7 (and our documented extensions) does not have."""


class StateMachine:
    """Current state, when it was entered, and the log of every transition."""

    def __init__(self, start_s: float = 0.0):
        self.state = State.INIT
        self.previous = State.INIT
        self.reason = 'start'
        self.entered_s = start_s
        self.history: List[Transition] = []

    def go(self, state: State, now_s: float, reason: str) -> Transition:
        """Take the edge to `state` (logged with `reason`); IllegalTransition if none exists."""
        if state not in ALLOWED_EDGES[self.state]:
            raise IllegalTransition('%s -> %s is not an edge of the state machine (%s)'
                                    % (self.state.name, state.name, reason))
        transition = Transition(now_s, self.state, state, reason)
        self.previous, self.state, self.reason, self.entered_s = self.state, state, reason, now_s
        self.history.append(transition)
        return transition

    def time_in_state_s(self, now_s: float) -> float:
        return max(0.0, now_s - self.entered_s)
