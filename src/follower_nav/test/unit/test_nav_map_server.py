"""nodes/map_server on bad map files (exits 1 naming the file, no master needed) and the
OccupancyGrid conversions it and the other nodes use."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from follower_nav.map_io import OccupancyMap, load_map, save_map
from follower_nav.ros_msgs import occupancy_grid, occupancy_map_from_msg, quaternion_to_yaw, yaw_to_quaternion

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NODE = os.path.join(ROOT, 'nodes', 'map_server')


def run_node(*args):
    env = dict(os.environ)
    env['PYTHONPATH'] = os.path.join(ROOT, 'src') + os.pathsep + env.get('PYTHONPATH', '')
    env['ROS_MASTER_URI'] = 'http://127.0.0.1:1'     # nothing there: a bad file must fail before
    return subprocess.run([sys.executable, NODE] + list(args), env=env, capture_output=True, text=True,
                          timeout=20)


@pytest.mark.parametrize('content, field', [
    ('image: m.pgm\nresolution: 0.05\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n', "'origin'"),
    ('image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n',
     "'resolution'"),
    ('image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n'
     'free_thresh: 0.2\n', 'does not exist'),
    ('image: [unclosed\n', 'not valid YAML'),
])
def test_malformed_map_file_exits_non_zero_naming_the_file(tmp_path, content, field):
    bad = tmp_path / 'bad_map.yaml'
    bad.write_text(content)
    result = run_node(str(bad))
    assert result.returncode == 2                 # bad configuration, as every node's
    assert str(bad) in result.stderr and field in result.stderr


def test_missing_map_file_exits_non_zero(tmp_path):
    result = run_node(str(tmp_path / 'nowhere.yaml'))
    assert result.returncode == 2 and 'nowhere.yaml' in result.stderr


def test_occupancy_grid_round_trip(tmp_path):
    data = np.zeros((3, 4), dtype=np.int8)
    data[0, 1] = 100
    data[2, 3] = -1
    occupancy = OccupancyMap(data, 0.1, (1.0, -2.0, 0.0))
    save_map(occupancy, str(tmp_path / 'm.yaml'))
    loaded = load_map(str(tmp_path / 'm.yaml'))
    msg = occupancy_grid(loaded.data, loaded, 'map')
    assert (msg.info.width, msg.info.height, msg.info.resolution) == (4, 3, pytest.approx(0.1))
    assert msg.data[1] == 100 and msg.data[2 * 4 + 3] == -1      # row 0 is the bottom row, row-major
    back = occupancy_map_from_msg(msg)
    assert np.array_equal(back.data, data) and (back.origin_x, back.origin_y) == (1.0, -2.0)
    msg.data = msg.data[:-1]
    with pytest.raises(ValueError):
        occupancy_map_from_msg(msg)


def test_quaternion_yaw():
    assert quaternion_to_yaw(yaw_to_quaternion(2.0)) == pytest.approx(2.0)
    zero = yaw_to_quaternion(0.0)
    zero.w = 0.0
    assert math.isnan(quaternion_to_yaw(zero))
