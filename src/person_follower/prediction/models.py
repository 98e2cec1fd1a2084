"""Regression models of one coordinate against time, chosen by name (paper Figure 5).

Every model fits ``value(tau)`` on the features (tau, tau^2) of eq. 6, where tau is
the time in seconds relative to the newest history sample (tau <= 0 on the history).
Centring time there keeps tau^2 small: raw ROS stamps (~1.7e9 s) squared would lose
every significant digit.

``lr`` is the paper's model, solved in closed form with numpy least squares (no
per-call scikit-learn overhead). ``lasso_cv``, ``huber`` and ``vblr`` are the
alternatives the paper compared, with scikit-learn's defaults on the same features.
``constant_velocity`` is the usual baseline: a straight line through the most recent
second of the walk. Adding a model means one class here and one line in MODELS.
"""
import abc
import warnings

import numpy as np


def quadratic_features(tau_s):
    """The (tau, tau^2) design of eq. 6 as an (k, 2) array."""
    tau_s = np.asarray(tau_s, dtype=float)
    return np.column_stack([tau_s, tau_s * tau_s])


class TrajectoryModel(abc.ABC):
    """One coordinate as a function of time: fit on the history, predict ahead."""

    name = ''
    min_points = 3          # fewest samples the fit is determined by

    @abc.abstractmethod
    def fit(self, tau_s, values):
        """Fit on history times tau_s (k,) (seconds, newest = 0) and values (k,); returns self."""

    @abc.abstractmethod
    def predict(self, tau_s):
        """Values at times tau_s (j,) in the same time base as fit."""


class LinearRegressionModel(TrajectoryModel):
    """Ordinary least squares on (1, tau, tau^2): eq. 6 of the paper."""

    name = 'lr'

    def __init__(self):
        self.coefficients = None      # (c, b, a) of value = c + b tau + a tau^2

    def fit(self, tau_s, values):
        tau_s = np.asarray(tau_s, dtype=float)
        design = np.column_stack([np.ones_like(tau_s), tau_s, tau_s * tau_s])
        self.coefficients, *_ = np.linalg.lstsq(design, np.asarray(values, dtype=float), rcond=None)
        return self

    def predict(self, tau_s):
        c, b, a = self.coefficients
        tau_s = np.asarray(tau_s, dtype=float)
        return c + tau_s * (b + a * tau_s)


class ConstantVelocityModel(TrajectoryModel):
    """A straight line fitted to the last window_s seconds: the walk's current velocity."""

    name = 'constant_velocity'
    min_points = 2

    def __init__(self, window_s=1.0):
        if not window_s > 0:
            raise ValueError('window_s must be > 0, got %r' % (window_s,))
        self.window_s = float(window_s)
        self.coefficients = None      # (c, b) of value = c + b tau

    def fit(self, tau_s, values):
        tau_s = np.asarray(tau_s, dtype=float)
        values = np.asarray(values, dtype=float)
        recent = tau_s >= tau_s[-1] - self.window_s
        if np.count_nonzero(recent) < 2:   # sparse history: the last two samples
            recent = np.arange(len(tau_s)) >= len(tau_s) - 2
        design = np.column_stack([np.ones(np.count_nonzero(recent)), tau_s[recent]])
        self.coefficients, *_ = np.linalg.lstsq(design, values[recent], rcond=None)
        return self

    def predict(self, tau_s):
        c, b = self.coefficients
        return c + b * np.asarray(tau_s, dtype=float)


class SklearnModel(TrajectoryModel):
    """A scikit-learn regressor on the (tau, tau^2) features."""

    def __init__(self, estimator):
        self.estimator = estimator

    def fit(self, tau_s, values):
        from sklearn.exceptions import ConvergenceWarning
        with warnings.catch_warnings():
            # Huber and LassoCV warn on small, well-fitting problems; the fit is still usable.
            warnings.simplefilter('ignore', ConvergenceWarning)
            self.estimator.fit(quadratic_features(tau_s), np.asarray(values, dtype=float))
        return self

    def predict(self, tau_s):
        return self.estimator.predict(quadratic_features(tau_s))


def _lasso_cv():
    from sklearn.linear_model import LassoCV
    model = SklearnModel(LassoCV(cv=5))
    model.name, model.min_points = 'lasso_cv', 5     # 5-fold CV needs 5 samples
    return model


def _huber():
    from sklearn.linear_model import HuberRegressor
    model = SklearnModel(HuberRegressor(max_iter=1000))
    model.name = 'huber'
    return model


def _vblr():
    # Variational Bayesian linear regression with one prior precision per weight (ARD),
    # as scikit-learn implements it (Bishop's VBLR with ARD priors).
    from sklearn.linear_model import ARDRegression
    model = SklearnModel(ARDRegression())
    model.name = 'vblr'
    return model


MODELS = {
    'lr': LinearRegressionModel,
    'lasso_cv': _lasso_cv,
    'huber': _huber,
    'vblr': _vblr,
    'constant_velocity': ConstantVelocityModel,
}


def make_model(name, **kwargs):
    """A fresh model by name; ValueError naming the choices for an unknown one."""
    if name not in MODELS:
        raise ValueError('unknown trajectory model %r; choose one of %s' % (name, ', '.join(sorted(MODELS))))
    return MODELS[name](**kwargs)
