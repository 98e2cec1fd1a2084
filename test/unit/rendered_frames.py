"""Rendered camera frames of one white-shirted target walking the lab corridor, for the perception
units (test_perception_partial_box.py, test_perception_appearance_faults.py): our own renderer,
no ROS, no image data stored."""
from person_follower.perception.position import CameraIntrinsics, optical_frame_in_map
from person_follower.simulation.scenario import load_scenario
from person_follower.simulation.world import SimulationConfig, SimulationWorld

from test_truth_boundary import MAP


def walking_target(folder, name, end_x_m, start_delay_s):
    """A scenario: the robot at (-0.5, 0) facing +x, the target standing at (1, 0) for start_delay_s,
    then walking at 1 m/s to (end_x_m, 0) and standing there."""
    path = folder / (name + '.yaml')
    path.write_text(
        'name: %s\nmap: %s\nduration_s: 10.0\nrobot:\n  start: [-0.5, 0.0, 0.0]\ntarget: target\npeople:\n'
        '  - id: target\n    path: [[1.0, 0.0], [%.1f, 0.0]]\n    segment_speeds_mps: [1.0]\n'
        '    start_delay_s: %.1f\n    shirt_rgb: [245, 245, 245]\n    trouser_rgb: [30, 35, 60]\n'
        % (name, MAP, end_x_m, start_delay_s))
    return load_scenario(str(path))


def render(scenario, count, dt_s, robot_speed_mps=0.0, robot_from_s=0.0):
    """[(time, image, depth, truth boxes, camera -> map, intrinsics)] of count frames dt_s apart; the
    robot drives straight on at robot_speed_mps from robot_from_s (stands before)."""
    world = SimulationWorld(scenario, config=SimulationConfig())
    cam = world.camera
    intrinsics = CameraIntrinsics(cam.fx, cam.fy, cam.cx, cam.cy, width=cam.width, height=cam.height)
    out = []
    for k in range(count):
        image, depth, truth = world.render_camera()
        (x, y), yaw = world.camera_pose()
        out.append((k * dt_s, image, depth, truth, optical_frame_in_map((x, y), cam.height_m, yaw), intrinsics))
        world.step(dt_s, robot_speed_mps if k * dt_s >= robot_from_s else 0.0, 0.0)
    return out
