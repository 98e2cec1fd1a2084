#!/usr/bin/python3
"""Evaluation throughput: 100 ground_truth episodes of the paper scenario, and where the time goes.

Runs tools/evaluate.py (paper_two_corners, paper/lr, walkers waiting as in the paper,
all cores) and profiles one episode of the lockstep runner with cProfile, splitting its
CPU time into the simulator (camera rendering, LiDAR, physics), the stack (perception,
prediction, control, navigation) and the judge's recording.

Writes results/bench/evaluation.json: episodes, wall_time_s, episodes_per_minute, the
episodes' CPU time (and the wall time it projects on idle cores), success_rate, load
averages, and the profile's shares (goal: 100 episodes in <= 10
minutes on 2 cores). BENCH_EVAL_EPISODES and BENCH_EVAL_PATIENCE override the defaults.
"""
import cProfile
import json
import os
import pstats
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.evaluation.experiment import EpisodeSpec, run_spec  # noqa: E402

EPISODES = int(os.environ.get('BENCH_EVAL_EPISODES', '100'))
PATIENCE = os.environ.get('BENCH_EVAL_PATIENCE', 'waits')
SCENARIO = os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml')
# (label, file suffix, function name): cumulative times of these calls, which do not nest in each other.
PARTS = [
    ('simulator: camera rendering', 'simulation/world.py', 'render_camera'),
    ('simulator: LiDAR scan', 'simulation/world.py', 'scan'),
    ('simulator: people and robot physics', 'simulation/world.py', 'step'),
    ('stack: perception (detector, tracker, identification, depth position)', 'evaluation/closed_loop.py',
     'perceive'),
    ('stack: control (state machine, prediction on loss, safety)', 'control/controller.py', 'update'),
    ('stack: navigation, local planner steps', 'follower_nav/navigator.py', 'step'),
    ('stack: navigation, scans into the costmap', 'evaluation/closed_loop.py', 'update_costmap'),
    ('stack: navigation, new goals (global plan)', 'follower_nav/navigator.py', 'set_goal'),
    ('judge: truth recording', 'evaluation/closed_loop.py', '__call__'),
    ('judge: measuring the episode', 'evaluation/judge.py', 'judge_episode'),
]


def load_average():
    with open('/proc/loadavg') as f:
        return ' '.join(f.read().split()[:3])


def profile_one_episode():
    """CPU seconds of one episode, split into PARTS (the rest is the runner's own bookkeeping)."""
    spec = EpisodeSpec(SCENARIO, 'paper', 'lr', 0, 7, patience=PATIENCE)
    profiler = cProfile.Profile(time.process_time)
    profiler.enable()
    metrics = run_spec(spec)
    profiler.disable()
    stats = pstats.Stats(profiler).stats
    total = sum(entry[2] for entry in stats.values())        # own time of every function: the CPU total
    shares = {}
    for label, suffix, name in PARTS:
        shares[label] = round(sum(entry[3] for (path, _, function), entry in stats.items()
                                  if function == name and path.endswith(suffix)), 2)
    shares['other (runner, observations, bookkeeping)'] = round(total - sum(shares.values()), 2)
    return {'cpu_s': round(total, 2), 'simulated_s': round(metrics['travel_time_s'], 1),
            'frames': metrics['frames'], 'parts_cpu_s': shares,
            'parts_percent': {k: round(100.0 * v / total, 1) for k, v in shares.items()}}


def main():
    out = os.path.join(ROOT, 'results', 'bench', 'evaluation_run')
    load_before = load_average()
    start = time.time()
    subprocess.check_call([sys.executable, os.path.join(ROOT, 'tools', 'evaluate.py'), '--episodes', str(EPISODES),
                           '--seed', '7', '--scenarios', 'paper_two_corners', '--methods', 'paper/lr',
                           '--patience', PATIENCE, '--plots', 'none', '--out', out])
    wall_s = time.time() - start
    load_after = load_average()
    with open(os.path.join(out, 'summary.json')) as f:
        summary = json.load(f)
    cell = summary['results']['paper/lr']['paper_two_corners']
    with open(os.path.join(out, 'episodes.json')) as f:
        episodes = [m for metrics in json.load(f).values() for m in metrics]
    cpu_s = sum(m['cpu_time_s'] for m in episodes)
    result = {
        'scenario': 'paper_two_corners', 'strategy': 'paper', 'model': 'lr', 'patience': PATIENCE,
        'episodes': EPISODES, 'jobs': os.cpu_count(), 'wall_time_s': round(wall_s, 1),
        'episodes_per_minute': round(60.0 * EPISODES / wall_s, 2),
        'episodes_wall_time_s': summary['wall_time_s'],
        # CPU seconds of the episodes themselves: on a loaded machine the wall time says little,
        # their CPU time over the cores says what an idle machine would take (contention inflates it).
        'episodes_cpu_time_s': round(cpu_s, 1), 'cpu_time_per_episode_s': round(cpu_s / len(episodes), 2),
        'projected_wall_time_s_idle': round(cpu_s / (os.cpu_count() or 1), 1),
        'success_rate': cell['success_rate'], 'success_ci95': cell['success_ci95'],
        'recovery_time_s_median': cell['recovery_time_s_median'],
        'load_average_before': load_before, 'load_average_after': load_after,
        'profile_one_episode': profile_one_episode(),
        'goal': '100 episodes in <= 600 s',
    }
    os.makedirs(os.path.join(ROOT, 'results', 'bench'), exist_ok=True)
    with open(os.path.join(ROOT, 'results', 'bench', 'evaluation.json'), 'w') as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))


if __name__ == '__main__':
    main()
