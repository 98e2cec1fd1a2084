"""The simulated sensors fire on physics ticks: a rate must divide the physics rate."""
import pytest

from follower_nav.ros_params import ParamError, dict_getter, read_dataclass
from person_follower.simulation.lockstep import LockstepRunner
from person_follower.simulation.node_params import SimulatorParams
from person_follower.simulation.sensor_schedule import period_ticks


def test_rates_that_divide_the_physics_rate_give_their_period():
    assert period_ticks(50.0, 25.0) == 2
    assert period_ticks(50.0, 10.0) == 5
    assert period_ticks(50.0, 50.0) == 1
    assert period_ticks(50.0, 16.667) == 3      # 50 / 3 written with three decimals
    assert period_ticks(50.0, 0.0) == 0         # off


@pytest.mark.parametrize('rate_hz', [30.0, 15.0, 20.0, 60.0])
def test_a_rate_the_ticks_cannot_deliver_is_refused_naming_it(rate_hz):
    # Rounded, 30 Hz on 50 Hz physics was delivered at 25 Hz and 15 Hz at 16.7 Hz, silently.
    with pytest.raises(ValueError, match=r'camera_rate_hz = %g must be the physics rate 50 Hz divided by a whole number'
                       % rate_hz):
        period_ticks(50.0, rate_hz, 'camera_rate_hz')


def _read(**given):
    values = {'scenario': 'a.yaml'}
    values.update(given)
    return read_dataclass(SimulatorParams, dict_getter(values))


def test_the_node_refuses_a_camera_rate_it_would_not_deliver():
    assert _read().camera_rate_hz == 25.0
    with pytest.raises(ParamError, match='camera_rate_hz = 30'):
        _read(camera_rate_hz=30.0)
    with pytest.raises(ParamError, match='scan_rate_hz = 7'):
        _read(scan_rate_hz=7.0)
    assert _read(physics_rate_hz=60.0, camera_rate_hz=30.0, odom_rate_hz=60.0).camera_rate_hz == 30.0


def test_the_lockstep_runner_refuses_it_too(tmp_path):
    with pytest.raises(ValueError, match='camera_rate_hz = 30'):
        LockstepRunner(None, None, camera_rate_hz=30.0)
