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
    ('wrong_target_frames', 'Wrong-target frames (another person chosen)', '{}', None),
    ('unmatched_choice_frames', 'Unmatched choices (a box overlapping nobody)', '{}', None),
    ('identity_switches', 'Identity switches', '{}', None),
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


def _draw_map(ax, occupancy_map):
    grid = np.full(occupancy_map.data.shape, 0.8)
    grid[occupancy_map.free_mask()] = 1.0
    grid[occupancy_map.occupied_mask()] = 0.0
    x0, y0 = occupancy_map.origin_x, occupancy_map.origin_y
    w, h = occupancy_map.size_m
    ax.imshow(grid, cmap='gray', origin='lower', extent=(x0, x0 + w, y0, y0 + h), vmin=0, vmax=1)


def draw_trajectory(ax, record, metrics, occupancy_map, compact=False):
    """Figure 10b/c of one episode into ``ax``: paths, losses, re-trackings, predictions and the
    goals the robot drove to (a cross, joined to the target's true position when it was scored)."""
    _draw_map(ax, occupancy_map)
    robot = np.array([s.robot_xy for s in record.samples])
    target = np.array([s.target_xy for s in record.samples if s.target_xy is not None])
    lw = 1.0 if compact else 2.0
    if len(target):
        ax.plot(target[:, 0], target[:, 1], '-', color='green', lw=lw, label='target')
    if len(robot):
        ax.plot(robot[:, 0], robot[:, 1], ':', color='blue', lw=lw, label='robot')
        if not compact:
            ax.annotate('S', robot[0], color='black', fontsize=12, weight='bold')
            ax.annotate('E', robot[-1], color='black', fontsize=12, weight='bold')
    if not compact:
        for time_s, predicted, goal in record.predictions:
            predicted = np.asarray(predicted)
            if len(predicted):
                ax.plot(predicted[:, 0], predicted[:, 1], '--', color='orange', lw=1)
            if goal is not None:
                ax.plot(goal[0], goal[1], 'o', mfc='none', mec='darkorange', ms=9)
    labelled = set()
    ms = 0.5 if compact else 1.0

    def mark(xy, style, label, **kwargs):
        if xy is None:
            return
        kwargs['ms'] = kwargs.get('ms', 8) * ms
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
        for goal in loss.get('goals', []):
            colour = 'darkgreen' if goal['hit'] else 'crimson'
            mark(goal['xy'], 'x', 'goal driven to (hit within 2 m: green)', color=colour, ms=9, mew=2)
            if goal['target_xy'] is not None:
                ax.plot([goal['xy'][0], goal['target_xy'][0]], [goal['xy'][1], goal['target_xy'][1]], '-',
                        color=colour, lw=0.8)
    if record.predictions and not compact:
        ax.plot([], [], '--', color='orange', label='predicted trajectories')
    if len(robot):
        pad = 1.0 if compact else 2.0
        xs = np.r_[robot[:, 0], target[:, 0] if len(target) else []]
        ys = np.r_[robot[:, 1], target[:, 1] if len(target) else []]
        ax.set_xlim(xs.min() - pad, xs.max() + pad)
        ax.set_ylim(ys.min() - pad, ys.max() + pad)
    ax.set_aspect('equal')
    if metrics['success']:
        outcome = 'success'
    else:
        outcome = 'reached, not success' if metrics.get('reached_destination') else 'failure'
    if compact:
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title('%d: %s' % (metrics.get('episode', 0), outcome), fontsize=7,
                     color='black' if metrics['success'] else 'crimson')
    else:
        ax.set_xlabel('x (m)')
        ax.set_ylabel('y (m)')
        ax.set_title('%s: %s, %s/%s' % (record.scenario, outcome, record.strategy, record.model))
        ax.legend(loc='best', fontsize=8)


def plot_trajectory(record, metrics, occupancy_map, path):
    """Figure 10b/c for one episode, as a PNG."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 9))
    draw_trajectory(ax, record, metrics, occupancy_map)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_episode_grid(episodes_by_method, occupancy_map, path, title, columns=10):
    """All episodes of one scenario, one block of rows per method: [(record, metrics)] per method."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    methods = sorted(episodes_by_method)
    rows_of = {m: max(1, math.ceil(len(episodes_by_method[m]) / columns)) for m in methods}
    rows = sum(rows_of.values())
    width = max(4, min(columns, max(len(v) for v in episodes_by_method.values())))
    fig, axes = plt.subplots(rows, width, figsize=(2.0 * width, 2.2 * rows + 0.6), squeeze=False)
    row = 0
    for method in methods:
        episodes = sorted(episodes_by_method[method], key=lambda e: e[1].get('episode', 0))
        for index in range(rows_of[method] * width):
            ax = axes[row + index // width][index % width]
            if index < len(episodes):
                draw_trajectory(ax, episodes[index][0], episodes[index][1], occupancy_map, compact=True)
            else:
                ax.axis('off')
        successes = sum(1 for _, m in episodes if m['success'])
        axes[row][0].set_ylabel('%s\n%d/%d' % (method, successes, len(episodes)), fontsize=8)
        row += rows_of[method]
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=70)
    plt.close(fig)


def plot_survival(curves, path, title):
    """Kaplan-Meier curves of the recovery time, one per method: {method: [(t, S(t))], ...}."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for method, (steps, horizon_s) in sorted(curves.items()):
        times = [0.0] + [t for t, _ in steps]
        values = [1.0] + [v for _, v in steps]
        times.append(max(horizon_s, times[-1]))
        values.append(values[-1])
        ax.step(times, values, where='post', label=method)
    ax.axhline(0.5, color='grey', lw=0.5, ls=':')
    ax.axhline(0.1, color='grey', lw=0.5, ls=':')
    ax.set_xlabel('time since the loss (s)')
    ax.set_ylabel('losses not yet recovered (Kaplan-Meier)')
    ax.set_ylim(0, 1.02)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def episode_trace(record, step_s=0.2, max_predictions=12, path_points=20):
    """A compact, JSON-ready copy of what the figures need of an episode's record."""
    samples, next_t = [], -math.inf
    for s in record.samples:
        if s.time_s >= next_t:
            samples.append([round(s.time_s, 3), round(s.robot_xy[0], 3), round(s.robot_xy[1], 3),
                            None if s.target_xy is None else round(s.target_xy[0], 3),
                            None if s.target_xy is None else round(s.target_xy[1], 3)])
            next_t = s.time_s + step_s
    stride = max(1, math.ceil(len(record.predictions) / max_predictions))
    predictions = []
    for time_s, path, goal in record.predictions[::stride]:
        every = max(1, math.ceil(len(path) / path_points))
        predictions.append([round(time_s, 3), [[round(x, 3), round(y, 3)] for x, y in list(path)[::every]],
                            None if goal is None else [round(goal[0], 3), round(goal[1], 3)]])
    return {'scenario': record.scenario, 'strategy': record.strategy, 'model': record.model,
            'samples': samples, 'predictions': predictions}


def record_from_trace(trace):
    """An EpisodeRecord holding a trace's samples and predictions (for the figures)."""
    from person_follower.evaluation.metrics import EpisodeRecord
    record = EpisodeRecord(trace['scenario'], trace['strategy'], trace['model'])
    for t, rx, ry, tx, ty in trace['samples']:
        record.add_sample(t, (rx, ry), None if tx is None else (tx, ty))
    record.predictions = [(t, [tuple(p) for p in path], None if goal is None else tuple(goal))
                          for t, path, goal in trace['predictions']]
    return record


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
