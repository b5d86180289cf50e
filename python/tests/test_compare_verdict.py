"""granpen.compare beside the slip line, with the verdicts of `granpen compare`'s report, on
in-memory curves built from the closed form with known factors."""
import math

import numpy as np
import pytest

import granpen

CONE = dict(material="angular", half_angle="30 deg", radius="5 mm")
Z = np.linspace(0.1e-3, 8.5e-3, 60)  # burial at 8.66 mm


def by_quantity(r):
    return {v["quantity"]: v for v in r["verdicts"]}


def test_closed_form_curve_agrees_and_slip_line_ratio_is_the_k_ratio():
    k = granpen.model(**CONE, depths=Z)
    r = granpen.compare(depth=Z, force=k["F_dry"], grain_diameter="0.2 mm", **CONE)
    v = by_quantity(r)
    assert v["D_TS"]["outcome"] == "agree"
    assert v["D_TS"]["value"] == pytest.approx(1.0, rel=1e-9)
    assert v["n(F_dry)"]["outcome"] == "agree"
    # F = Eq. (10) with the closed-form K_phi: against the net it is K_phi / K_phi(net).
    sl = r["slipline"]
    assert sl is not None and sl["n"] == 60
    assert r["d_ts_slipline"]["mean"] == pytest.approx(k["K_phi"] / sl["K_phi"], rel=1e-9)
    assert v["D_TS (slip line)"]["value"] == pytest.approx(r["d_ts_slipline"]["mean"], rel=1e-12)
    assert r["verdict"].startswith(f"{len(r['verdicts'])} comparisons: ")
    assert all(x["outcome"] in {"agree", "disagree", "inconclusive"} for x in r["verdicts"])


def test_half_the_force_disagrees_with_a_reason():
    k = granpen.model(**CONE, depths=Z)
    r = granpen.compare(depth=Z, force=0.5 * k["F_dry"], grain_diameter="0.2 mm", **CONE)
    d_ts = by_quantity(r)["D_TS"]
    assert d_ts["outcome"] == "disagree"
    assert d_ts["hi"] < 1.0 or d_ts["value"] < d_ts["lo"]
    assert "below the band" in d_ts["reason"]


def test_unknown_grain_size_leaves_the_continuum_window_inconclusive():
    k = granpen.model(**CONE, depths=Z)
    r = granpen.compare(depth=Z, force=k["F_dry"], **CONE)
    window = [v for v in r["verdicts"] if "continuum window" in v["quantity"]]
    assert window and all(v["outcome"] == "inconclusive" for v in window)
    assert all("grain size is not known" in v["reason"] for v in window)


def test_wet_curve_is_judged_on_its_cohesive_part():
    c = 300.0
    dry = granpen.model(**CONE, depths=Z)["F_dry"]
    wet_model = granpen.model(**CONE, cohesion=c, depths=Z)
    wet = wet_model["F_dry"] + wet_model["F_C"]  # Eq. (11) exactly: D_LB = 1
    r = granpen.compare(depth=Z, force=wet, cohesion=c, dry_depth=Z, dry_force=dry,
                        grain_diameter="0.2 mm", **CONE)
    v = by_quantity(r)
    assert v["D_LB"]["outcome"] == "agree"
    assert v["D_LB"]["cohesion"] == c
    assert v["D_LB"]["value"] == pytest.approx(1.0, rel=1e-6)
    assert r["d_lb_slipline"]["mean"] == pytest.approx(wet_model["K_c"] / r["slipline"]["K_c"], rel=1e-6)


def test_without_a_net_only_the_closed_form_is_judged():
    k = granpen.model(**CONE, depths=Z)
    r = granpen.compare(depth=Z, force=k["F_dry"], slipline_n=0, **CONE)
    assert r["slipline"] is None and r["d_ts_slipline"] is None
    assert r["d_ts"]["mean"] == pytest.approx(1.0, rel=1e-9)
    with pytest.raises(ValueError, match="slipline_n = 2"):
        granpen.compare(depth=Z, force=k["F_dry"], slipline_n=2, **CONE)
    with pytest.raises(ValueError, match="wall_friction"):
        granpen.compare(depth=Z, force=k["F_dry"], wall_friction=3.0, **CONE)
