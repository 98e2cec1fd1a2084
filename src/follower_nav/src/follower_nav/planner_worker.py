"""The global planner off the control loop: move_base's planner thread, its search in a child process.

move_base plans in its own thread (planThread): the control loop hands it a request and, under a
lock, takes the latest finished plan from a slot, so that replanning never delays a command. Here
the search (scikit-image's MCP, scipy's csgraph) holds Python's global interpreter lock for its
whole run, so a thread alone would still stop the control loop as long: measured on
maps/lab_corridor at load 31, a 10 ms loop was up to 1.29 s late beside a planning thread (0.6 s a
plan). The thread of ``AsyncPlanner`` therefore only carries requests to a child process
(``python -m follower_nav.planner_worker``, the same CostmapPlanner on a copy of the costmap's
static part and the cost grid of each request) and waits for its answers, blocked in a pipe read,
which releases the lock.

    planner = AsyncPlanner(costmap, global_planner_params)
    planner.request(goal_id, start_xy, goal_xy, costmap.cost, now_s)   # never blocks; the latest wins
    result = planner.take()     # a PlanResult once one is done, else None
    planner.alive               # false once the child died: plan inline (Navigator does)

A request waiting while the child plans is replaced by a newer one (latest wins), so requests
never queue up behind a slow plan. No rospy here: nodes/move_base wires it into its Navigator.
"""
import os
import pickle
import signal
import struct
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

HEADER = struct.Struct('<Q')


@dataclass
class PlanResult:
    goal_id: int
    requested_s: float                 # the caller's clock at the request (the plan's age)
    path: Optional[np.ndarray]         # (N, 2) map points, or None on failure
    error: Optional[Tuple[str, str, bool]] = None   # PlanningError (code, message, permanent)
    elapsed_s: float = 0.0             # the search's own time in the child (wall)


def _write(stream, obj):
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(HEADER.pack(len(data)))
    stream.write(data)
    stream.flush()


def _read(stream):
    header = stream.read(HEADER.size)
    if len(header) < HEADER.size:
        raise EOFError('planner worker pipe closed')
    (size,) = HEADER.unpack(header)
    data = stream.read(size)
    if len(data) < size:
        raise EOFError('planner worker pipe closed')
    return pickle.loads(data)


class AsyncPlanner:
    """Global plans from a child process; requests and results through one slot each."""

    def __init__(self, costmap, params, python=None):
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
        self._proc = subprocess.Popen([python or sys.executable, '-m', 'follower_nav.planner_worker'],
                                      stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env)
        self._cond = threading.Condition()
        self._request = None            # (goal_id, start, goal, cost, requested_s): the next to send
        self._in_flight = None          # goal_id being planned
        self._result: Optional[PlanResult] = None
        self._setup = (costmap, params)  # sent first, by the thread
        self.alive = True
        self.error = ''
        self.plans = 0
        self._thread = threading.Thread(target=self._run, name='planner', daemon=True)
        self._thread.start()

    def request(self, goal_id, start_xy, goal_xy, cost, requested_s):
        """Ask for a plan (replacing a request not yet sent); returns at once."""
        with self._cond:
            self._request = (int(goal_id), tuple(float(v) for v in start_xy[:2]),
                             tuple(float(v) for v in goal_xy[:2]), cost, float(requested_s))
            self._cond.notify()

    def pending(self, goal_id) -> bool:
        """A plan for goal_id is asked for or being made."""
        with self._cond:
            return self._in_flight == goal_id or (self._request is not None and self._request[0] == goal_id)

    def take(self) -> Optional[PlanResult]:
        """The newest finished plan, once (None when none came since the last take)."""
        with self._cond:
            result, self._result = self._result, None
            return result

    def close(self):
        with self._cond:
            self.alive = False
            self._cond.notify()
        try:
            self._proc.stdin.close()
        except OSError:
            pass
        try:
            self._proc.wait(2.0)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()

    def _run(self):
        try:
            _write(self._proc.stdin, ('setup',) + self._setup)
            self._setup = None
            while True:
                with self._cond:
                    while self._request is None and self.alive:
                        self._cond.wait()
                    if not self.alive:
                        return
                    goal_id, start, goal, cost, requested_s = self._request
                    self._request = None
                    self._in_flight = goal_id
                _write(self._proc.stdin, ('plan', start, goal, cost))
                path, error, elapsed_s = _read(self._proc.stdout)
                with self._cond:
                    self._in_flight = None
                    self._result = PlanResult(goal_id, requested_s, path, error, elapsed_s)
                    self.plans += 1
        except (OSError, EOFError, pickle.PickleError, ValueError) as exc:
            with self._cond:
                self.alive = False
                self._in_flight = None
                self.error = 'planner worker stopped: %s' % exc


def serve(stdin, stdout):
    """The child: a CostmapPlanner answering ('plan', start, goal, cost) with (path, error, elapsed)."""
    from follower_nav.global_planner import CostmapPlanner, PlanningError
    message = _read(stdin)
    if message[0] != 'setup':
        raise ValueError('planner worker: expected setup, got %r' % (message[0],))
    _, costmap, params = message
    planner = CostmapPlanner(costmap, params)
    while True:
        try:
            kind, start, goal, cost = _read(stdin)
        except EOFError:
            return
        costmap.cost = cost
        started = time.perf_counter()
        try:
            path, error = planner.make_plan(start, goal), None
        except PlanningError as exc:
            path, error = None, (exc.code, str(exc), exc.permanent)
        _write(stdout, (path, error, time.perf_counter() - started))


if __name__ == '__main__':
    # roslaunch's SIGINT to move_base reaches its process group: the child ends when move_base
    # closes the pipe (or dies: end of file), not with a KeyboardInterrupt traceback in the log.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    serve(sys.stdin.buffer, sys.stdout.buffer)
