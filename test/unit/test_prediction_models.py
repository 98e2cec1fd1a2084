"""The regression models of Figure 5 on (tau, tau^2), and the closed-form lr against scikit-learn."""
import numpy as np
import pytest
from sklearn.linear_model import LinearRegression

from person_follower.prediction.models import MODELS, ConstantVelocityModel, make_model, quadratic_features

TAU = np.arange(-49, 1) * 0.1          # 50 samples at 10 Hz, newest at tau = 0
AHEAD = np.arange(1, 101) * 0.1


def test_lr_recovers_an_exact_parabola():
    values = 1.0 + 2.0 * TAU + 0.5 * TAU ** 2
    model = make_model('lr').fit(TAU, values)
    assert model.coefficients == pytest.approx([1.0, 2.0, 0.5], abs=1e-12)
    # 10 s ahead: 1 + 20 + 50 = 71
    assert model.predict([10.0])[0] == pytest.approx(71.0, abs=1e-9)


def test_lr_matches_sklearn_linear_regression_to_1e_9():
    rng = np.random.default_rng(4)
    for _ in range(20):
        coefficients = rng.normal(size=3)
        values = coefficients @ np.vstack([np.ones_like(TAU), TAU, TAU ** 2]) + rng.normal(0, 0.05, TAU.size)
        ours = make_model('lr').fit(TAU, values).predict(AHEAD)
        reference = LinearRegression().fit(quadratic_features(TAU), values).predict(quadratic_features(AHEAD))
        assert np.max(np.abs(ours - reference)) < 1e-9


@pytest.mark.parametrize('name', ['lasso_cv', 'huber', 'vblr'])
def test_sklearn_models_follow_a_noisy_walk(name):
    # x = 3 + 0.5 tau walked at 0.5 m/s with 5 cm noise: 1 s ahead near 3.5 m.
    rng = np.random.default_rng(1)
    values = 3.0 + 0.5 * TAU + rng.normal(0, 0.05, TAU.size)
    model = make_model(name).fit(TAU, values)
    assert model.name == name
    assert model.predict([0.0, 1.0]) == pytest.approx([3.0, 3.5], abs=0.1)


def test_constant_velocity_uses_the_last_window_only():
    # Standing still until tau = -1 s, then walking at 0.5 m/s: the last second decides.
    values = np.where(TAU < -1.0, 0.0, 0.5 * (TAU + 1.0))
    model = ConstantVelocityModel(window_s=1.0).fit(TAU, values)
    assert model.coefficients == pytest.approx([0.5, 0.5], abs=1e-9)
    assert model.predict([2.0])[0] == pytest.approx(1.5, abs=1e-9)


def test_constant_velocity_with_a_sparse_history_uses_the_last_two_samples():
    model = ConstantVelocityModel(window_s=0.5).fit([-4.0, -2.0, 0.0], [9.0, 0.0, 1.0])
    assert model.predict([1.0])[0] == pytest.approx(1.5)


def test_every_model_is_made_by_name_and_an_unknown_name_is_refused():
    assert set(MODELS) == {'lr', 'lasso_cv', 'huber', 'vblr', 'constant_velocity'}
    for name in MODELS:
        assert make_model(name).name == name
    with pytest.raises(ValueError, match='choose one of'):
        make_model('gaussian_process')
