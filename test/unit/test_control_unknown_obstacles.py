"""Lockstep check of issue 14 item 4's clearance for a person the camera does not see: the
lead's door_after_corner episode 1 bystander, standing in the side room 60 degrees off the
robot's heading as it follows the target in (test/unit/data/door_bystander.yaml). Before scan
returns off the map got their own clearance the robot passed them at 0.09-0.10 m."""
import os

from person_follower.evaluation.experiment import EpisodeSpec, run_spec

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, 'data', 'door_bystander.yaml')


def test_the_robot_keeps_0_2_m_from_a_bystander_out_of_view_and_still_follows_through_the_door():
    metrics = run_spec(EpisodeSpec(SCENARIO, 'lop_search', 'lr', 0, 1, randomise=False))
    assert metrics['success']
    assert metrics['collisions'] == 0
    assert metrics['min_person_clearance_moving_m'] >= 0.2
