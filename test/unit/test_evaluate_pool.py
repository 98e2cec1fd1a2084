"""tools/evaluate.py --pool: runs with disjoint episodes add up to one run of all of them;
the belief's comparison with the best other method (issue 12's goals) on hand-made cells."""
import json
import os
import subprocess
import sys

from person_follower.evaluation.experiment import against_best_other

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENARIO = os.path.join(HERE, 'data', 'short_corner.yaml')


def evaluate(*args):
    run = subprocess.run([sys.executable, os.path.join(ROOT, 'tools', 'evaluate.py')] + list(args),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=600)
    return run.returncode, run.stderr


def summary(folder):
    with open(os.path.join(folder, 'summary.json')) as f:
        return json.load(f)


def test_two_runs_of_disjoint_episodes_pool_into_the_run_of_both(tmp_path):
    common = ['--seed', '3', '--scenarios', SCENARIO, '--methods', 'paper/lr', '--plots', 'none',
              '--jobs', '1']
    whole, first, second, pooled = (str(tmp_path / n) for n in ('whole', 'first', 'second', 'pooled'))
    assert evaluate('--episodes', '2', '--out', whole, *common)[0] == 0
    assert evaluate('--episodes', '1', '--out', first, *common)[0] == 0
    assert evaluate('--episodes', '1', '--first-episode', '1', '--out', second, *common)[0] == 0
    assert evaluate('--pool', ','.join([first, second]), '--out', pooled)[0] == 0
    a, b = summary(whole), summary(pooled)
    assert b['results'] == a['results'] and b['table2'] == a['table2']
    assert b['by_patience']['natural']['against_best_other'] == a['by_patience']['natural']['against_best_other']
    assert b['total_episodes'] == 2 and len(b['pooled_from']) == 2
    with open(os.path.join(pooled, 'report.md')) as f:
        assert 'Pooled from 2 runs' in f.read()
    # The same episodes twice are refused, naming the cell.
    code, err = evaluate('--pool', ','.join([first, first]), '--out', str(tmp_path / 'twice'))
    assert code == 2 and 'holds episodes [0] of natural|paper/lr|short_corner again' in err


def cell(success_rate, time_lost_s_mean, losses, episodes=10):
    return {'success_rate': success_rate, 'time_lost_s_mean': time_lost_s_mean, 'losses': losses,
            'episodes': episodes}


def test_the_belief_against_the_best_other_method():
    cells = {'belief/belief': {'door': cell(1.0, 4.0, 10), 'bend': cell(0.8, 12.0, 20)},
             'lop_search/lr': {'door': cell(0.9, 6.0, 10), 'bend': cell(0.9, 8.0, 20)},
             'paper/lr': {'door': cell(0.6, 20.0, 10), 'bend': cell(0.7, 30.0, 20)}}
    comparison = against_best_other(cells)
    door, bend = comparison['scenarios']['door'], comparison['scenarios']['bend']
    assert door['at_least_as_often'] and door['best_other_success'] == 'lop_search/lr'
    assert not bend['at_least_as_often'] and bend['best_other_success_rate'] == 0.9
    assert bend['least_other_time_lost'] == 'lop_search/lr'
    assert not comparison['recovers_at_least_as_often_everywhere']
    # Mean recovery time: time lost over losses, censored losses kept: (40 + 120) / 30 s against
    # lop_search's (60 + 80) / 30 s.
    assert abs(comparison['mean_recovery_time_s']['belief/belief'] - 160.0 / 30) < 1e-9
    assert comparison['best_other'] == 'lop_search/lr'
    assert abs(comparison['mean_recovery_time_ratio'] - 160.0 / 140.0) < 1e-9
    assert against_best_other({'belief/belief': cells['belief/belief']}) is None
    assert against_best_other({'lop_search/lr': cells['lop_search/lr'], 'paper/lr': cells['paper/lr']}) is None
