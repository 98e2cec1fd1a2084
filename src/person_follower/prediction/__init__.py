"""Online target trajectory prediction (paper Section 3.4) and a map-aware predictor.

``make_predictor(name, **params)`` gives an object with
``predict(times_s, positions_m, occupancy_map) -> PredictionResult`` for every name in
``PREDICTORS``: the regression models of models.MODELS (``lr`` is the paper's) through
TrajectoryPredictor, ``lr_map`` and ``cv_map`` (the paper's LR, or constant velocity, with eq. 7's
hold only before a wall, turn_hold), ``map_aware`` through MapAwarePredictor and ``belief`` (particles of
where the lost target may be, thinned by what the camera saw) through BeliefPredictor.
"""
import inspect


def _predictor_classes():
    from person_follower.prediction.belief import BeliefPredictor
    from person_follower.prediction.map_aware import MapAwarePredictor
    from person_follower.prediction.models import MODELS
    from person_follower.prediction.trajectory import TrajectoryPredictor
    from person_follower.prediction.turn_hold import ConstantVelocityTurnHoldPredictor, TurnHoldPredictor
    classes = {name: TrajectoryPredictor for name in MODELS}
    classes['lr_map'] = TurnHoldPredictor
    classes['cv_map'] = ConstantVelocityTurnHoldPredictor
    classes['map_aware'] = MapAwarePredictor
    classes['belief'] = BeliefPredictor
    return classes


PREDICTORS = ('lr', 'lasso_cv', 'huber', 'vblr', 'constant_velocity', 'lr_map', 'cv_map', 'map_aware', 'belief')


def make_predictor(name, **params):
    """A predictor by name. One parameter set (the node's YAML) configures any of them:
    parameters of the other predictor class are ignored, unknown ones refused."""
    classes = _predictor_classes()
    if name not in classes:
        raise ValueError('unknown predictor %r; choose one of %s' % (name, ', '.join(PREDICTORS)))
    known = set()
    for candidate in set(classes.values()):
        known |= set(inspect.signature(candidate.__init__).parameters) - {'self', 'model'}
    unknown = sorted(set(params) - known)
    if unknown:
        raise ValueError('unknown predictor parameter(s): %s' % ', '.join(unknown))
    cls = classes[name]
    accepted = set(inspect.signature(cls.__init__).parameters)
    kwargs = {key: value for key, value in params.items() if key in accepted}
    if cls.__name__ == 'TrajectoryPredictor':
        return cls(model=name, **kwargs)
    return cls(**kwargs)
