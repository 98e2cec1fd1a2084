#!/usr/bin/python3
"""Simulator benchmark: lockstep real-time factor and the ROS node's CPU at 1x, for both person models.

Writes results/bench/simulator.json:
  lockstep_realtime_factor  simulated s per wall s, paper scenario, scans at 10 Hz, no rendering (goal >= 20)
  lockstep_realtime_factor_with_camera  {sprites, blocks}: the same with the 30 Hz RGB-D camera rendered
  render_ms_median          {sprites, blocks}: one 640x480 RGB-D frame (goal for sprites <= 8 ms)
  ros_cpu_percent_1x        {sprites, blocks}: simulator node CPU (% of one core) at 1x, camera 30 Hz,
                            scan 10 Hz (goal <= 35)
  loadavg                   /proc/loadavg before and after (others' work on the shared cores)
"""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'src'))
sys.path.insert(0, os.path.join(ROOT, 'src', 'follower_nav', 'src'))   # follower_nav, its own catkin package
from person_follower.simulation.lockstep import LockstepRunner  # noqa: E402
from person_follower.simulation.policies import GroundTruthFollower  # noqa: E402
from person_follower.simulation.scenario import load_scenario  # noqa: E402
from person_follower.simulation.world import PERSON_MODELS, SimulationConfig, SimulationWorld  # noqa: E402

SCENARIO = os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml')


def lockstep_rtf(render_camera, duration_s, person_model='sprites'):
    runner = LockstepRunner(load_scenario(SCENARIO), GroundTruthFollower(), seed=0, render_camera=render_camera,
                            config=SimulationConfig(person_model=person_model))
    start = time.perf_counter()
    log = runner.run(duration_s=duration_s)
    return log.duration_s / (time.perf_counter() - start), log


def render_ms(person_model):
    world = SimulationWorld(load_scenario(SCENARIO), config=SimulationConfig(person_model=person_model))
    world.render_camera()
    times = []
    for _ in range(60):
        start = time.perf_counter()
        world.render_camera()
        times.append((time.perf_counter() - start) * 1000.0)
        world.step(0.05, 0.3, 0.05)
    return float(np.median(times))


def cpu_seconds(pid):
    with open('/proc/%d/stat' % pid) as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def descendants(root_pid):
    """(pid, command line) of every process below root_pid."""
    children = {}
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            with open('/proc/%s/stat' % entry) as f:
                ppid = int(f.read().rsplit(')', 1)[1].split()[1])
            with open('/proc/%s/cmdline' % entry, 'rb') as f:
                cmdline = f.read().replace(b'\0', b' ').decode(errors='replace')
        except (OSError, ValueError, IndexError):
            continue
        children.setdefault(ppid, []).append((int(entry), cmdline))
    found, todo = [], [root_pid]
    while todo:
        for pid, cmdline in children.get(todo.pop(), []):
            found.append((pid, cmdline))
            todo.append(pid)
    return found


def ros_cpu_percent(person_model, measure_s=20.0):
    """CPU of the simulator node under roslaunch at 1x; None when ROS is not sourced."""
    if '.ws' not in os.environ.get('ROS_PACKAGE_PATH', ''):
        return None
    port = 11500 + os.getpid() % 400
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    launch = subprocess.Popen(['roslaunch', '-p', str(port), 'person_follower', 'sim.launch', 'speed:=1.0',
                               'stack:=false', 'diagnostics:=false', 'person_model:=' + person_model],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    try:
        pid = None
        for _ in range(150):
            time.sleep(0.2)
            found = [p for p, cmdline in descendants(launch.pid) if '__name:=simulator ' in cmdline]
            if found:
                pid = found[0]
                break
        if pid is None:
            return None
        time.sleep(5.0)                                   # start-up and warm-up
        c0, t0 = cpu_seconds(pid), time.monotonic()
        time.sleep(measure_s)
        return 100.0 * (cpu_seconds(pid) - c0) / (time.monotonic() - t0)
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)


def main():
    load_before = open('/proc/loadavg').read().split()[:3]
    rtf, log = lockstep_rtf(render_camera=False, duration_s=None)
    result = {
        'scenario': 'paper_two_corners',
        'episode_sim_s': round(log.duration_s, 2),
        'lockstep_realtime_factor': round(rtf, 1),
        'lockstep_realtime_factor_with_camera': {},
        'render_ms_median': {},
        'ros_cpu_percent_1x': {},
        'goals': {'lockstep_realtime_factor': '>= 20', 'render_ms_median.sprites': '<= 8',
                  'ros_cpu_percent_1x.sprites': '<= 35'},
    }
    for model in PERSON_MODELS:
        result['lockstep_realtime_factor_with_camera'][model] = round(lockstep_rtf(True, 20.0, model)[0], 2)
        result['render_ms_median'][model] = round(render_ms(model), 2)
        cpu = ros_cpu_percent(model)
        result['ros_cpu_percent_1x'][model] = None if cpu is None else round(cpu, 1)
    result['loadavg'] = {'before': load_before, 'after': open('/proc/loadavg').read().split()[:3]}
    os.makedirs(os.path.join(ROOT, 'results', 'bench'), exist_ok=True)
    with open(os.path.join(ROOT, 'results', 'bench', 'simulator.json'), 'w') as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))


if __name__ == '__main__':
    main()
