"""Reports of an episode: metrics.json, a Table-1-style report.md and the trajectory figure.

The figure follows the paper's Figure 10b/c: the robot's path (blue, dotted), the
target's (green), at each loss the target (empty green circle) and the robot
(filled blue) at the last observed moment, at each re-tracking the robot (empty
black) and the target (filled red), and the predicted trajectories with their goals.
"""
import json
import math
import os

import numpy as np

# The paper's Table 1 (10 runs on the real robot): averages.
PAPER_TABLE_1 = {
    'success_rate': 0.9,
    'target_distance_m': 23.2, 'robot_distance_m': 21.4, 'travel_time_s': 47.6, 'average_velocity_mps': 0.45,
    'frames': 1157, 'tracked_frames': 730, 'tracking_rate': 0.63, 'fps': 24.4,
    'corners': [
        {'lost_at_s': 12.13, 'recovered_at_s': 17.66, 'recovery_time_s': 5.52, 'tdr_lost_m': 3.95,
         'tdr_recovered_m': 6.71, 'recovery_distance_m': 2.76, 'recovery_velocity_mps': 0.50},
        {'lost_at_s': 33.84, 'recovered_at_s': 40.75, 'recovery_time_s': 6.91, 'tdr_lost_m': 15.31,
         'tdr_recovered_m': 19.01, 'recovery_distance_m': 3.70, 'recovery_velocity_mps': 0.53},
    ],
}
# Table 2 (one corner): the proposed method against the earlier LOP + random search.
PAPER_TABLE_2 = {'recovery_time_s': 4.13, 'previous_work_recovery_time_s': 15.6, 'tracking_rate': 0.84}

OVERALL_ROWS = [
    ('success', 'Experiment success', '{}', 'success_rate'),
    ('target_distance_m', "Target's travel distance (m)", '{:.1f}', 'target_distance_m'),
    ('robot_distance_m', "Robot's travel distance (m)", '{:.1f}', 'robot_distance_m'),
    ('travel_time_s', "Robot's travel time (s)", '{:.1f}', 'travel_time_s'),
    ('average_velocity_mps', "Robot's average velocity (m/s)", '{:.2f}', 'average_velocity_mps'),
    ('frames', 'No. of frames', '{}', 'frames'),
    ('tracked_frames', 'Successful tracking (frames)', '{}', 'tracked_frames'),
    ('tracking_rate', 'Successful tracking rate', '{:.2f}', 'tracking_rate'),
    ('fps', 'FPS', '{:.1f}', 'fps'),
    ('collisions', 'Collisions', '{}', None),
]
CORNER_ROWS = [
    ('lost_at_s', 'Time when lost (s)', '{:.2f}'),
    ('recovered_at_s', 'Time when recovered (s)', '{:.2f}'),
    ('recovery_time_s', 'Recovery time (s)', '{:.2f}'),
    ('tdr_lost_m', 'TDR when losing (m)', '{:.2f}'),
    ('tdr_recovered_m', 'TDR when recovering (m)', '{:.2f}'),
    ('recovery_distance_m', 'Recovery distance (m)', '{:.2f}'),
    ('recovery_velocity_mps', 'Recovery velocity (m/s)', '{:.2f}'),
]


def _fmt(value, pattern):
    if value is None:
        return '-'
    if isinstance(value, bool):
        return 'O' if value else 'X'
    try:
        return pattern.format(value)
    except (ValueError, TypeError):
        return str(value)


def report_markdown(metrics, title='Demo'):
    """A Table-1-style comparison of one episode with the paper's averages."""
    heading = '# %s: %s (strategy %s, predictor %s)' % (title, metrics['scenario'], metrics['strategy'],
                                                        metrics['model'])
    lines = [heading, '',
             'Simulated run against the paper\'s Table 1 (averages of 10 runs on the real robot).', '',
             '| Performance measure | this run | paper (Table 1 average) |', '| --- | --- | --- |']
    for key, label, pattern, paper_key in OVERALL_ROWS:
        paper = PAPER_TABLE_1.get(paper_key) if paper_key else None
        paper_text = '90 %' if paper_key == 'success_rate' else _fmt(paper, pattern)
        lines.append('| %s | %s | %s |' % (label, _fmt(metrics.get(key), pattern), paper_text))
    for index, loss in enumerate(metrics['recoveries']):
        paper = PAPER_TABLE_1['corners'][index] if index < 2 else {}
        lines += ['', '### Loss %d (%s)' % (index + 1, ' -> '.join(loss['states'])), '',
                  '| Performance measure | this run | paper (Corner %d average) |' % (index + 1) if index < 2
                  else '| Performance measure | this run | paper |', '| --- | --- | --- |']
        for key, label, pattern in CORNER_ROWS:
            lines.append('| %s | %s | %s |' % (label, _fmt(loss.get(key), pattern), _fmt(paper.get(key), pattern)))
    if not metrics['recoveries']:
        lines += ['', 'The target was never lost.']
    lines += ['', '## State transitions', '']
    for change in metrics.get('transitions', []):
        lines.append('- %.2f s %s -> %s: %s' % (change['time_s'], change['from'], change['to'], change['reason']))
    return '\n'.join(lines) + '\n'


def _position_at(samples, time_s, which):
    best = min(samples, key=lambda s: abs(s.time_s - time_s))
    return best.robot_xy if which == 'robot' else best.target_xy


def plot_trajectory(record, metrics, occupancy_map, path):
    """Figure 10b/c for one episode, as a PNG."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 9))
    grid = np.full(occupancy_map.data.shape, 0.8)
    grid[occupancy_map.free_mask()] = 1.0
    grid[occupancy_map.occupied_mask()] = 0.0
    x0, y0 = occupancy_map.origin_x, occupancy_map.origin_y
    w, h = occupancy_map.size_m
    ax.imshow(grid, cmap='gray', origin='lower', extent=(x0, x0 + w, y0, y0 + h), vmin=0, vmax=1)
    robot = np.array([s.robot_xy for s in record.samples])
    target = np.array([s.target_xy for s in record.samples if s.target_xy is not None])
    if len(target):
        ax.plot(target[:, 0], target[:, 1], '-', color='green', lw=2, label='target')
    if len(robot):
        ax.plot(robot[:, 0], robot[:, 1], ':', color='blue', lw=2, label='robot')
        ax.annotate('S', robot[0], color='black', fontsize=12, weight='bold')
        ax.annotate('E', robot[-1], color='black', fontsize=12, weight='bold')
    for time_s, predicted, goal in record.predictions:
        predicted = np.asarray(predicted)
        if len(predicted):
            ax.plot(predicted[:, 0], predicted[:, 1], '--', color='orange', lw=1)
        if goal is not None:
            ax.plot(goal[0], goal[1], 'o', mfc='none', mec='darkorange', ms=9)
    labelled = set()

    def mark(xy, style, label, **kwargs):
        if xy is None:
            return
        ax.plot(xy[0], xy[1], style, label=None if label in labelled else label, **kwargs)
        labelled.add(label)
    for loss in metrics['recoveries']:
        mark(_position_at(record.samples, loss['lost_at_s'], 'target'), 'o', 'target at loss (TP)',
             mfc='none', mec='green', ms=11, mew=2)
        mark(_position_at(record.samples, loss['lost_at_s'], 'robot'), 'o', 'robot at loss (RP)', color='blue', ms=8)
        if loss.get('recovered_at_s') is not None:
            mark(_position_at(record.samples, loss['recovered_at_s'], 'robot'), 'o', 'robot at re-tracking',
                 mfc='none', mec='black', ms=11, mew=2)
            mark(_position_at(record.samples, loss['recovered_at_s'], 'target'), 'o', 'target at re-tracking',
                 color='red', ms=7)
    if record.predictions:
        ax.plot([], [], '--', color='orange', label='predicted trajectories')
    if len(robot):
        pad = 2.0
        xs = np.r_[robot[:, 0], target[:, 0] if len(target) else []]
        ys = np.r_[robot[:, 1], target[:, 1] if len(target) else []]
        ax.set_xlim(xs.min() - pad, xs.max() + pad)
        ax.set_ylim(ys.min() - pad, ys.max() + pad)
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    outcome = 'success' if metrics['success'] else 'failure'
    ax.set_title('%s: %s, %s/%s' % (record.scenario, outcome, record.strategy, record.model))
    ax.legend(loc='best', fontsize=8)
    ax.set_aspect('equal')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_episode_report(record, metrics, occupancy_map, out_dir, title='Demo'):
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, 'metrics.json'), 'w') as f:
        json.dump(_json_ready(metrics), f, indent=2)
    with open(os.path.join(out_dir, 'report.md'), 'w') as f:
        f.write(report_markdown(metrics, title))
    plot_trajectory(record, metrics, occupancy_map, os.path.join(out_dir, 'trajectory.png'))


def _json_ready(value):
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    return value
