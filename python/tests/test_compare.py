"""granpen.compare: the paper's ratios D_TS, D_MALT, D_LB and the power-law fit on in-memory
curves built with known factors."""
import math

import numpy as np
import pytest

import granpen

DEG = math.pi / 180
CONE = dict(material="angular", half_angle=60 * DEG, radius=5e-3)


def closed_form(cohesion=0.0, depths=None):
    return granpen.model(**CONE, cohesion=cohesion, depths=depths)


def test_dry_curve_recovers_the_factor():
    z = np.linspace(0.1e-3, 2.5e-3, 40)  # burial at 2.89 mm: F ~ z^3 throughout
    k = closed_form(depths=z)
    force = 0.7 * k["F_dry"]  # F_dry includes f(Theta) = 3: D_TS = 0.7, D_MALT = 2.1
    r = granpen.compare(depth=z, force=force, **CONE)
    assert k["f_theta"] == pytest.approx(3.0, rel=1e-12)
    assert r["d_ts"]["mean"] == pytest.approx(0.7, rel=1e-12)
    assert r["d_ts"]["sd"] < 1e-12
    assert r["d_ts"]["count"] == 32  # the last 80 % of 40 rows
    assert r["d_malt"]["mean"] == pytest.approx(2.1, rel=1e-12)
    assert r["fit"]["exponent"] == pytest.approx(3.0, abs=1e-9)
    assert r["fit"]["r_squared"] == pytest.approx(1.0, abs=1e-12)
    assert r["d_lb"] is None
    # Over the whole curve (fraction 1) the first row takes part too.
    assert granpen.compare(depth=z, force=force, fraction=1.0, **CONE)["d_ts"]["count"] == 40


def test_wet_curve_gives_d_lb_of_the_cohesive_part():
    z_dry = np.linspace(0.1e-3, 2.5e-3, 50)
    z_wet = np.linspace(0.2e-3, 2.4e-3, 30)
    c = 300.0
    dry = 0.8 * closed_form(depths=z_dry)["F_dry"]
    wet_model = closed_form(cohesion=c, depths=z_wet)
    # F_wet = dry part (0.8 of Eq. 10) + 0.5 of the cohesive term K_c C S_p.
    wet = 0.8 * wet_model["F_dry"] + 0.5 * wet_model["F_C"]
    r = granpen.compare(depth=z_wet, force=wet, cohesion=c, dry_depth=z_dry, dry_force=dry, **CONE)
    assert r["d_ts"]["mean"] == pytest.approx(0.8, rel=1e-12)
    # F_C from the dry curve interpolated linearly onto the wet depths: exact up to the
    # interpolation error of z^3 on the dry grid.
    assert r["d_lb"]["mean"] == pytest.approx(0.5, rel=2e-3)
    assert r["F_C"].shape == r["F_C_depth"].shape


def test_compare_errors():
    z = np.linspace(1e-3, 2e-3, 5)
    with pytest.raises(ValueError, match="dry curve"):
        granpen.compare(depth=z, force=z, cohesion=100.0, **CONE)
    with pytest.raises(ValueError, match="5 depths but 3 forces"):
        granpen.compare(depth=z, force=z[:3], **CONE)
    # Two rows cannot give a power-law fit: granpen's ComputeError is a RuntimeError.
    with pytest.raises(RuntimeError):
        granpen.compare(depth=z[:2], force=z[:2], **CONE)
