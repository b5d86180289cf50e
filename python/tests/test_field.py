"""granpen.field: the slip-line net from Python; Prandtl-Reissner's strip N_q in closed form,
and the net and grid arrays."""
import math

import numpy as np
import pytest

import granpen

DEG = math.pi / 180


@pytest.mark.parametrize("phi_deg", [20.0, 30.0])
def test_strip_nq_is_the_closed_form(phi_deg):
    phi = phi_deg * DEG
    r = granpen.field(geometry="strip", phi=phi, surcharge=1000.0, radius=0.5, n=24)
    nq = math.exp(math.pi * math.tan(phi)) * math.tan(math.pi / 4 + phi / 2) ** 2
    assert r["N_q"] == pytest.approx(nq, rel=1e-6)
    assert r["N_c"] == pytest.approx((nq - 1) / math.tan(phi), rel=1e-6)
    assert r["average_pressure"] == pytest.approx(1000.0 * nq, rel=1e-6)
    assert r["force"] == pytest.approx(1000.0 * nq * 1.0, rel=1e-6)  # B = 2b = 1 m
    assert r["force_unit"] == "N/m"
    assert not r["folded"]


def test_net_arrays_hold_the_stress_of_each_node():
    r = granpen.field(geometry="strip", phi="30 deg", surcharge="1 kPa", radius="0.5 m", n=12)
    net = r["net"]
    n = len(net["r"])
    assert n > 100
    for key in ("z", "sigma_r", "sigma_z", "sigma_theta", "tau_rz", "p", "psi", "region"):
        assert net[key].shape == (n,), key
    assert net["cells"].shape[1] == 4 and net["cells"].max() < n
    assert set(np.unique(net["cell_corners"])) <= {3, 4}
    # On the free surface (z = 0) beyond the strip the vertical stress is the surcharge.
    surface = (np.abs(net["z"]) < 1e-12) & (net["r"] > 0.5 + 1e-9)
    assert surface.sum() >= 12
    np.testing.assert_allclose(net["sigma_z"][surface], 1000.0, rtol=1e-9)
    # Under the base (z = 0, r < b) sigma_z is the bearing pressure N_q q (uniform, weightless).
    wall = r["wall"]
    np.testing.assert_allclose(wall["sigma_z"], r["average_pressure"], rtol=1e-6)


def test_grid_samples_the_net():
    r = granpen.field(geometry="circle", phi=30 * DEG, surcharge=1000.0, radius=0.05, n=16,
                      grid_n=21)
    g = r["grid"]
    assert g["r"].shape == (21,)
    assert g["sigma_z"].shape == (g["z"].size, 21)
    inside = g["inside"] > 0.5
    assert inside.any() and (~inside).any()
    assert np.isnan(g["sigma_z"][~inside]).all()
    assert np.isfinite(g["sigma_z"][inside]).all()
    # Linear interpolation on the net's triangles: inside the range of the node values, and
    # the free surface's sigma_z = q on the grid row z = 0 beyond the punch.
    for key in ("sigma_r", "sigma_z", "tau_rz", "p"):
        node = r["net"][key]
        tol = 1e-9 * np.abs(node).max()
        assert node.min() - tol <= g[key][inside].min() and g[key][inside].max() <= node.max() + tol
    assert g["z"][0] == pytest.approx(0.0, abs=1e-12)
    row = (g["r"] > 0.05 + 1e-9) & inside[0]
    assert row.sum() >= 5
    np.testing.assert_allclose(g["sigma_z"][0][row], 1000.0, rtol=1e-9)


def test_cone_reports_the_closed_form_beside_the_net():
    # Theta = 60 deg > beta = 30 deg: the load acts through a stagnant cone of half-angle beta.
    r = granpen.field(geometry="cone", phi="30 deg", surcharge=1000.0, radius=5e-3,
                      half_angle="60 deg", n=30)
    assert r["rigid_zone"]
    assert r["wall_half_angle"] == pytest.approx(30 * DEG, rel=1e-12)
    assert r["K_phi_closed_form"] == pytest.approx(
        granpen.model(material="angular", half_angle=30 * DEG, radius=5e-3)["K_phi"])
    assert r["N_q"] > 0


def test_field_errors():
    with pytest.raises(ValueError, match="geometry"):
        granpen.field(geometry="sphere", phi=0.5, surcharge=1.0, radius=1.0)
    with pytest.raises(ValueError, match="friction angle phi"):
        granpen.field(geometry="strip", phi=30, surcharge=1.0, radius=1.0)
    with pytest.raises(ValueError, match="half_angle"):
        granpen.field(geometry="cone", phi=0.5, surcharge=1.0, radius=1.0)
