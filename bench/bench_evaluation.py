#!/usr/bin/python3
"""Evaluation throughput: 100 randomised episodes of the paper scenario on the lockstep runner.

Writes results/bench/evaluation.json: episodes, wall_time_s, episodes_per_minute,
success_rate (goal: 100 episodes in <= 10 minutes on 2 cores).
"""
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EPISODES = int(os.environ.get('BENCH_EVAL_EPISODES', '100'))


def main():
    out = os.path.join(ROOT, 'results', 'bench', 'evaluation_run')
    start = time.time()
    subprocess.check_call([sys.executable, os.path.join(ROOT, 'tools', 'evaluate.py'), '--episodes', str(EPISODES),
                           '--seed', '7', '--scenarios', 'paper_two_corners', '--strategies', 'paper',
                           '--models', 'lr', '--out', out])
    wall_s = time.time() - start
    with open(os.path.join(out, 'summary.json')) as f:
        summary = json.load(f)
    cell = summary['results']['paper/lr']['paper_two_corners']
    result = {
        'scenario': 'paper_two_corners', 'strategy': 'paper', 'model': 'lr', 'episodes': EPISODES,
        'jobs': os.cpu_count(), 'wall_time_s': round(wall_s, 1),
        'episodes_per_minute': round(60.0 * EPISODES / wall_s, 2),
        'episodes_wall_time_s': summary['wall_time_s'],
        'success_rate': cell['success_rate'], 'success_ci95': cell['success_ci95'],
        'recovery_time_s_mean': cell['recovery_time_s_mean'],
        'goal': '100 episodes in <= 600 s',
    }
    with open(os.path.join(ROOT, 'results', 'bench', 'evaluation.json'), 'w') as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))


if __name__ == '__main__':
    main()
