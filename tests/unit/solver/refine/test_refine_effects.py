"""refine on sessions whose truth has one effect the declared model (type 1, linear tyre) lacks:
the right effect is added, the held-out error falls and the effect's parameters come back
within 20 %; with no undeclared effect nothing is added.

Truths: the virtual rig's effects (digressive damper, sprung submass), its exponential tyre
(Table 5-8 values), and -- implemented here, independently of both the virtual rig's effect
code and refine's -- unsprung mass growing with inertance, by giving each setup its own
session with m_u = m_u0 + kappa b_s in the car data.
"""

import numpy as np
import pytest
from refine_sessions import FAST, config, run_refine, truth_name, write_session
from rig_sessions import EXP_TYRE

from inerter.model.tyres import make_vertical_tyre
from inerter.solver.refine.kernel import describing_tyre

SUB_K = 20.0 * (2 * np.pi * 12.0) ** 2  # 20 kg at 12 Hz
KAPPA = 0.08

_CACHE = {}


def _case(name, d):
    if name in _CACHE:
        return _CACHE[name]
    rigs = [d / f"{name}.h5"]
    if name == "none":
        write_session(rigs[0], config())
    elif name == "tyre":
        cfg = config()
        cfg["car"]["tyre"] = EXP_TYRE
        write_session(rigs[0], cfg)
    elif name == "digressive":
        write_session(
            rigs[0],
            config(
                effects={
                    truth_name("damper_digressive"): {
                        "knee_velocity": {"front": "0.05 m/s", "rear": "0.05 m/s"},
                        "high_speed_rate": {"front": "400 N*s/m", "rear": "400 N*s/m"},
                    }
                }
            ),
        )
    elif name == "topmount":
        write_session(
            rigs[0], config(effects={"damper_top_mount": {"k_m": {"front": "60 kN/m", "rear": "60 kN/m"}}})
        )
    elif name == "submass":
        write_session(
            rigs[0],
            config(
                effects={
                    "sprung_submass": {"mass": "20 kg", "stiffness": f"{SUB_K} N/m", "damping": "150 N*s/m"}
                }
            ),
        )
    elif name == "unsprung":
        base = config()
        conv_runs = [r for r in base["runs"] if r["setup"] == "conventional"]
        write_session(rigs[0], config(setups=[base["setups"][0]], runs=conv_runs))
        for i, st in enumerate(base["setups"][1:]):
            b = {ax: float(st["values"][ax]["b_s"].split()[0]) for ax in ("front", "rear")}
            cfg = config(setups=[st], runs=[r for r in base["runs"] if r["setup"] == st["id"]], seed=20 + i)
            # the independent truth: m_u = m_u0 + kappa b_s, written into the car data
            cfg["car"]["unsprung_mass"] = {
                "front": f"{14 + KAPPA * b['front']} kg",
                "rear": f"{15 + KAPPA * b['rear']} kg",
            }
            p = d / f"unsprung_{st['id']}.h5"
            write_session(p, cfg)
            rigs.append(p)
    rep = run_refine(rigs)
    _CACHE[name] = rep
    return rep


def _p(rep, key):
    return rep["effects"][0]["parameters"][key]["value"]


def test_no_undeclared_effect_adds_nothing(refine_dir):
    rep = _case("none", refine_dir)
    assert rep["effects_added"] == []
    assert rep["error_after"] == rep["error_before"]
    assert rep["unexplained"] == []


@pytest.mark.parametrize(
    "case,effect",
    [
        ("tyre", "tyre_nonlinear"),
        ("digressive", "damper_digressive"),
        ("submass", "sprung_submass"),
        ("unsprung", "unsprung_mass_from_inertance"),
        ("topmount", "damper_top_mount"),
    ],
)
def test_right_effect_added_and_held_out_error_falls(refine_dir, case, effect):
    rep = _case(case, refine_dir)
    assert rep["effects_added"][:1] == [effect]
    assert len(rep["effects_added"]) == 1, rep["candidates"]
    # "clearly": at least the loop's 8 % acceptance margin, in practice much more
    assert rep["error_after"] < 0.92 * rep["error_before"]
    assert rep["in_sample_after"] < rep["in_sample_before"]


def test_digressive_parameters_recovered(refine_dir):
    rep = _case("digressive", refine_dir)
    for ax in ("front", "rear"):
        assert _p(rep, f"extra/digressive/knee_{ax}") == pytest.approx(0.05, rel=0.2)
        assert _p(rep, f"extra/digressive/c_high_{ax}") == pytest.approx(400.0, rel=0.2)


def test_submass_parameters_recovered(refine_dir):
    rep = _case("submass", refine_dir)
    assert _p(rep, "extra/submass/mass") == pytest.approx(20.0, rel=0.2)
    assert _p(rep, "extra/submass/stiffness") == pytest.approx(SUB_K, rel=0.2)
    assert _p(rep, "extra/submass/damping") == pytest.approx(150.0, rel=0.2)


def test_top_mount_recovered(refine_dir):
    """A network effect: c_s -> series(c_s, k_m) rewritten into the corner network."""
    rep = _case("topmount", refine_dir)
    for ax in ("front", "rear"):
        assert _p(rep, f"{ax}/k_m") == pytest.approx(60e3, rel=0.2)
    assert rep["network"] == "parallel(k_s, series(c_s, k_m), b_s)"


def test_unsprung_growth_recovered(refine_dir):
    rep = _case("unsprung", refine_dir)
    assert _p(rep, "extra/unsprung/kappa") == pytest.approx(KAPPA, rel=0.2)


def test_tyre_law_recovered(refine_dir):
    """The damping law's three parameters, and the stiffness law where the runs measured it.

    The deflections of these runs span about one decade, over which a exp(-b x) + k_t0 is
    close to degenerate in (a, b, k_t0); what the data fix is the describing-function
    stiffness at the measured amplitudes, so that is what is compared.
    """
    rep = _case("tyre", refine_dir)
    tyre = rep["refined_model"]["tyre"]
    assert tyre["model"] == "exponential"
    for ax in ("front", "rear"):
        truth = make_vertical_tyre("exponential", EXP_TYRE[ax])
        fit = make_vertical_tyre("exponential", tyre[ax])
        X = np.geomspace(2e-4, 2e-3, 8)
        k_t, _ = describing_tyre(truth, X, X * 60)
        k_f, _ = describing_tyre(fit, X, X * 60)
        assert np.allclose(k_f, k_t, rtol=0.2), ax
        for p in ("d", "n", "c_t0"):
            assert tyre[ax][p] == pytest.approx(truth.as_dict()[p], rel=0.2), (ax, p)


def test_unexplained_residual_is_reported_not_pinned(refine_dir):
    """Truth with a sprung submass, candidates without it: nothing is added, and the residual is
    reported as unexplained where it lives (body acceleration around the 12 Hz submass mode)."""
    import dataclasses

    from inerter.solver.refine.effects import EFFECTS

    _case("submass", refine_dir)
    rs = dataclasses.replace(FAST, candidates=tuple(n for n in EFFECTS if n != "sprung_submass"))
    rep = run_refine([refine_dir / "submass.h5"], rs)
    assert rep["effects_added"] == []
    where = {(u["channel"], u["band"]) for u in rep["unexplained"]}
    assert ("body_acc", "hub") in where
    bands = rep["diagnosis"]["bands_hz"]["hub"]
    assert bands[0] < 12.0 < bands[1]
