"""The per-frame fast paths give the same values as the library calls they replace."""

from __future__ import annotations

import numpy as np
from filterpy.kalman import KalmanFilter

from perception.estimate import _transition_and_noise
from perception.geometry import _largest_eigenvalue_exceeds, _median, _norm3
from perception.kalman_tracker import _kf_predict, _kf_update


def test_median_and_norm_match_numpy():
    rng = np.random.default_rng(0)
    for n in list(range(1, 40)) + [81, 128, 289]:
        v = (rng.random(n) * 3).astype(np.float32)
        assert _median(v) == float(np.median(v))
    for _ in range(2000):
        x = rng.normal(size=3) * rng.choice([1e-3, 1.0, 1e3])
        assert _norm3(x) == float(np.linalg.norm(x))


def test_eigenvalue_bound_decides_as_eigvalsh():
    rng = np.random.default_rng(1)
    for _ in range(2000):
        a = rng.normal(size=(3, 3)) * rng.choice([1e-3, 1e-1, 1.0])
        cov = a @ a.T
        limit = float(rng.choice([1e-3, 1e-2, 0.1, 0.3, 1.0]))
        exact = float(np.sqrt(np.max(np.linalg.eigvalsh(cov)))) > limit
        assert _largest_eigenvalue_exceeds(cov, limit * limit, limit) == exact


def test_inline_kalman_steps_match_filterpy():
    rng = np.random.default_rng(2)
    a, b = KalmanFilter(dim_x=9, dim_z=3), KalmanFilter(dim_x=9, dim_z=3)
    x0 = rng.normal(size=9)
    m = rng.normal(size=(9, 9))
    p0 = m @ m.T
    for kf in (a, b):
        kf.x = x0.copy()
        kf.P = p0.copy()
        kf.H = np.hstack([np.eye(3), np.zeros((3, 6))])
    for _ in range(20):
        f, q = _transition_and_noise(0.04, 150.0)
        a.F, a.Q = f, q
        a.predict()
        _kf_predict(b, f, q)
        z = rng.normal(size=3)
        s = rng.normal(size=(3, 3)) * 1e-2
        r = s @ s.T + 1e-6 * np.eye(3)
        a.update(z, R=r)
        _kf_update(b, z, r)
        assert np.array_equal(a.x, b.x)
        assert np.array_equal(a.P, b.P)
