"""granpen.invert: phi and C' recovered from a closed-form curve, and intervals that follow
the noise."""
import math

import numpy as np
import pytest

import granpen

DEG = math.pi / 180


def curve(phi_deg, cohesion, points=30):
    r = granpen.model(material="angular", friction_angle=phi_deg * DEG, half_angle=30 * DEG,
                      radius=5e-3, cohesion=cohesion, points=points)
    return r["depth"], r["F_wet"]


def test_recovers_phi_and_cohesion_of_a_model_curve():
    z, f = curve(27.0, 350.0)
    r = granpen.invert(depth=z, force=f, material="angular", half_angle=30 * DEG, radius=5e-3)
    assert r["phi"] / DEG == pytest.approx(27.0, abs=1e-6)
    assert r["cohesion"] == pytest.approx(350.0, rel=1e-6)
    assert r["points"] == 30
    lo, hi = r["phi_interval"]
    assert lo <= r["phi"] <= hi
    lo, hi = r["cohesion_interval"]
    assert lo <= r["cohesion"] <= hi
    assert r["rms_residual_N"] < 1e-9 * f.max()


def test_noisy_curve_interval_contains_the_truth():
    z, f = curve(32.0, 200.0, points=60)
    rng = np.random.default_rng(5)
    noisy = f * (1 + 0.02 * rng.standard_normal(f.size))
    r = granpen.invert(depth=z, force=noisy, material="angular", half_angle="30 deg",
                       radius="5 mm", confidence=0.99)
    lo, hi = r["phi_interval"]
    assert lo < 32.0 * DEG < hi
    assert 0 < r["phi_se"] < 1 * DEG
    assert r["rms_residual"] == pytest.approx(0.02, rel=0.3)  # relative weighting
    clo, chi = r["cohesion_interval"]
    assert clo < 200.0 < chi


def test_refuses_a_curve_that_cannot_separate_the_terms():
    with pytest.raises(ValueError, match="depth"):
        granpen.invert(depth=[1e-3, 2e-3], force=[1e-3], material="angular", half_angle=0.5,
                       radius=5e-3)
    with pytest.raises(ValueError):
        granpen.invert(depth=[1e-3, 1.1e-3, 1.2e-3], force=[1e-3, 1.1e-3, 1.2e-3],
                       material="angular", half_angle=0.5, radius=5e-3)
