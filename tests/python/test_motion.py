# Motion and MarkerFit: vectorised P(t) and V(t), the curves as arrays.
import numpy as np
import pytest

import mocap
from conftest import SAMPLE


@pytest.fixture(scope="module")
def fitted():
    return mocap.fit(mocap.read(SAMPLE), ["RHAND", "TOOL"])


def test_position_shapes_and_clamping(fitted):
    m = fitted["RHAND"].pieces[0]
    assert m.position(m.start_s).shape == (3,)
    t = np.linspace(m.start_s, m.end_s, 1001)
    p = m.position(t)
    assert p.shape == (1001, 3) and np.isfinite(p).all()
    assert np.array_equal(m.position(m.start_s - 5.0), m.position(m.start_s))  # the object rests
    assert np.isnan(fitted["RHAND"].position(m.start_s - 5.0)).all()  # no piece there


def test_fast_and_exact_agree(fitted):
    m = fitted["TOOL"].pieces[0]
    t = np.linspace(m.start_s, m.end_s, 5000)
    assert np.abs(m.position(t) - m.position(t, exact=True)).max() < 1e-3
    # Decreasing times restart the cursor and give the same points.
    assert np.array_equal(m.position(t[::-1])[::-1], m.position(t))


def test_velocity_is_the_derivative(fitted):
    m = fitted["TOOL"].pieces[0]
    t = np.linspace(m.start_s + 0.1, m.end_s - 0.1, 200)
    h = 1e-5
    fd = (m.position(t + h, exact=True) - m.position(t - h, exact=True)) / (2 * h)
    v = m.velocity(t)
    assert np.abs(fd - v).max() < 1e-3 * max(1.0, np.abs(v).max())


def test_curves_as_arrays(fitted):
    m = fitted["RHAND"].pieces[0]
    q, s = m.path, m.graph
    n = m.segments
    assert q["knots"].shape == (n + 1,) and q["control_points_mm"].shape == (n, 4, 3)
    assert s["control_points_mm"].shape[1] == 4
    assert s["knots_s"][0] == m.start_s and s["knots_s"][-1] == m.end_s
    assert np.all(np.diff(m.distance(np.linspace(m.start_s, m.end_s, 100))) >= 0)  # S rises
    # Q and S are continuous: each segment starts where the one before ends.
    b = q["control_points_mm"]
    assert np.array_equal(b[1:, 0], b[:-1, 3])
    g = s["control_points_mm"]
    assert np.array_equal(g[1:, 0], g[:-1, 3])
    # S's first value is the distance along Q at the start.
    assert m.distance(np.array([m.start_s]))[0] == g[0, 0]
