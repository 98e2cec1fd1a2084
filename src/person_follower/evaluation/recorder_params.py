"""Parameters of nodes/episode_recorder (make demo), as a typed dataclass.

Units and ranges as config/episode_recorder.yaml documents them (a unit test compares
them); read with follower_nav.ros_params.read_dataclass, which raises ParamError naming
the parameter.
"""
from dataclasses import dataclass

from follower_nav.ros_params import Bounds, parameter


@dataclass
class EpisodeRecorderParams:
    scenario: str = parameter('', doc_range='path')
    output_dir: str = parameter('results/demo', doc_range='path')
    strategy: str = parameter('paper')
    model: str = parameter('lr')
    detector: str = parameter('ssd')
    timeout_s: float = parameter(0.0, 's', Bounds(0.0))
    sample_rate_hz: float = parameter(10.0, 'Hz', Bounds(0.0, 100.0, low_open=True))
    patience: str = parameter('')

    def validate(self):
        if not self.scenario:
            raise ValueError('scenario must name the scenario being run')
        if not self.output_dir:
            raise ValueError('output_dir must name a folder')
