"""granpen.model: the WG-MALT closed form from Python, against the CLI's C++ answer, the
reference table of tests/closedform/wg_malt_test.cpp and the paper's printed coefficients."""
import math

import numpy as np
import pytest

import granpen

DEG = math.pi / 180


def test_kphi_at_30_deg_is_the_cli_value(granpen_cli, tmp_path):
    r = granpen.model(material="angular", half_angle=30 * DEG, radius=5e-3)
    cli = granpen_cli(["model", "--material", "angular", "--half-angle", "30deg",
                       "--radius", "5mm"], tmp_path)
    assert r["friction_angle"] == pytest.approx(30 * DEG, rel=1e-15)
    assert r["K_phi"] == pytest.approx(cli["K_phi"], rel=1e-12)
    assert r["K_c"] == pytest.approx(cli["K_c"], rel=1e-12)
    assert r["f_theta"] == pytest.approx(cli["f_theta"], rel=1e-12)
    assert r["beta"] == pytest.approx(cli["beta_deg"] * DEG, rel=1e-12)
    # The converged reconstruction (tests/closedform/wg_malt_test.cpp, 7 digits) and the paper's
    # printed K_c = 70.4 for ANGULAR (within 1 %).
    assert r["K_phi"] == pytest.approx(41.936972, rel=1e-6)
    assert r["K_c"] == pytest.approx(70.904916, rel=1e-6)
    assert r["K_c"] == pytest.approx(70.4, rel=0.01)


def test_spherical_matches_the_printed_coefficients():
    r = granpen.model(material="spherical", half_angle=30 * DEG, radius=5e-3)
    assert r["friction_angle"] == pytest.approx(21 * DEG)
    assert r["K_phi"] == pytest.approx(11.7, rel=0.01)  # Iikawa & Katsuragi (2024)
    assert r["K_c"] == pytest.approx(27.7, rel=0.01)
    assert r["beta"] / DEG == pytest.approx(34.5, abs=1e-12)


def test_curve_arrays_follow_eqs_10_to_13():
    z = np.array([0.0, 1e-3, 4e-3, 8e-3, 20e-3])
    r = granpen.model(material="angular", half_angle="60 deg", radius="5 mm", cohesion="400 Pa",
                      depths=z)
    theta, radius = 60 * DEG, 5e-3
    rp = np.minimum(z * math.tan(theta), radius)
    zb = radius / math.tan(theta)
    vp = np.where(z <= zb, math.pi * z**3 * math.tan(theta)**2 / 3,
                  math.pi * zb**3 * math.tan(theta)**2 / 3 + math.pi * radius**2 * (z - zb))
    f_theta = math.tan(theta) / math.tan(math.pi / 4 - 15 * DEG)
    assert r["f_theta"] == pytest.approx(f_theta, rel=1e-12)
    np.testing.assert_allclose(r["depth"], z)
    np.testing.assert_allclose(r["R_p"], rp, rtol=1e-12)
    np.testing.assert_allclose(r["V_p"], vp, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(r["F_dry"], f_theta * r["K_phi"] * 2500 * 0.6 * 9.8 * vp,
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r["F_C"], r["K_c"] * 400 * math.pi * rp**2, rtol=1e-12)
    np.testing.assert_allclose(r["F_wet"], r["F_dry"] + r["F_C"], rtol=1e-12)


def test_default_depths_are_the_cli_grid(granpen_cli, tmp_path):
    r = granpen.model(material="angular", half_angle=30 * DEG, radius=5e-3, points=7)
    assert len(r["depth"]) == 7
    assert r["depth"][-1] == pytest.approx(r["burial_depth"], rel=1e-15)
    cli = granpen_cli(["model", "--material", "angular", "--half-angle", "30deg", "--radius",
                       "5mm", "--points", "7"], tmp_path)
    assert r["F_wet"][-1] == pytest.approx(cli["F_wet_at_depth_max_N"], rel=1e-12)


def test_overrides_and_units():
    a = granpen.model(half_angle="30 deg", radius="5 mm", friction_angle="25 deg",
                      density="2.5 g/cm3", packing_fraction=0.6,
                      depths=[2e-3])
    b = granpen.model(material="angular", friction_angle=25 * DEG, half_angle=30 * DEG,
                      radius=0.005, depths=np.array([2e-3]))
    assert a["K_phi"] == b["K_phi"]
    assert a["F_dry"][0] == b["F_dry"][0]


def test_errors_become_python_exceptions():
    # A half-angle of 30 given as a number is 30 rad: refused, naming the value in degrees.
    with pytest.raises(ValueError, match=r"half-angle Theta = 1718\.87 deg must be in \(0, 90\) deg"):
        granpen.model(material="angular", half_angle=30, radius=5e-3)
    with pytest.raises(granpen.InputError, match="no density"):
        granpen.model(half_angle=0.5, radius=5e-3, friction_angle=0.5, packing_fraction=0.6)
    with pytest.raises(ValueError, match="radius"):
        granpen.model(material="angular", half_angle=0.5, radius="5 kg")
    with pytest.raises(ValueError, match="depths"):
        granpen.model(material="angular", half_angle=0.5, radius=5e-3, depths=[[1e-3]])
    with pytest.raises(TypeError):
        granpen.model(material="angular", half_angle=0.5, radius=5e-3, cohesion=[1.0])
    with pytest.raises(OSError, match="missing.toml"):
        granpen.dem_pack("missing.toml", "out")
    assert issubclass(granpen.InputError, ValueError)
    assert issubclass(granpen.FileError, OSError)
    assert issubclass(granpen.ComputeError, RuntimeError)
