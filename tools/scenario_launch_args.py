#!/usr/bin/python3
"""Print shell assignments MAP, START_X, START_Y, START_YAW for a scenario (used by make demo).

The map server and the localizer need the scenario's map and start pose as launch
arguments; reading them from the scenario keeps the two in step.
"""
import os
import shlex
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from follower_nav.geometry import wrap_angle  # noqa: E402
from person_follower.simulation.scenario import ScenarioError, load_scenario  # noqa: E402


def main():
    try:
        scenario = load_scenario(sys.argv[1])
    except (ScenarioError, IndexError) as exc:
        print('echo %s >&2; exit 2' % shlex.quote(str(exc) or 'usage: scenario_launch_args.py SCENARIO'))
        return
    maps = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'maps')
    if os.path.dirname(scenario.map_path) != os.path.abspath(maps):
        print('echo %s >&2; exit 2' % shlex.quote('%s: the map must be one of maps/ for the map server'
                                                  % scenario.source))
        return
    x, y, yaw = scenario.robot.start
    map_name = os.path.splitext(os.path.basename(scenario.map_path))[0]
    yaw = wrap_angle(yaw)
    print('MAP=%s START_X=%.3f START_Y=%.3f START_YAW=%.4f' % (shlex.quote(map_name), x, y, yaw))


if __name__ == '__main__':
    main()
