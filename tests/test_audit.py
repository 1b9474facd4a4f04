"""The audit compares like with like: Table 4's poles paired with the project's by mode
identity, the residual as its modal content (recovered from a signal), the sweep selected by
its pitch share; and the bus built from a mass budget that a body can have."""
import numpy as np
import pytest

from conftest import CONFIG, vehicle

REF = __import__("yaml").safe_load((CONFIG / "paper_reference.yaml").read_text())
G = REF["table3_control_gains"]
KP = np.array([G[a]["kp_nm_per_rad"] for a in ("roll", "yaw", "pitch")])
KD = np.array([G[a]["kd_nms_per_rad"] for a in ("roll", "yaw", "pitch")])


@pytest.fixture(scope="module")
def veh():
    return vehicle()


def test_table4_poles_are_paired_by_mode_not_by_rank(veh):
    """The paper's 0.059197 Hz rigid pole goes with the project's rigid roll pole, not with the
    lowest pole (yaw, as pairing by rank did); each dipole pole with a pole of the same plane and
    symmetry of the dipoles' first bending; the real poles have no counterpart and say so."""
    from marsis_sim.analysis import audit_poles as ap
    cl = ap.closed_loop_modes(veh, KP, KD)
    t = ap.table4(veh, KP, KD)["closed_loop"]
    pairs = {r["paper_hz"]: r for r in t["pairs"]}
    roll = next(p for p in cl if p.kind == "rigid" and p.axis == "roll")
    lowest = min(cl, key=lambda p: p.frequency_hz)
    assert lowest.axis == "yaw" and lowest.frequency_hz < roll.frequency_hz     # what rank pairing took
    assert pairs[0.059197]["ours_hz"] == roll.frequency_hz
    by_hz = {p.frequency_hz: p for p in cl}
    for paper_hz, ident in ap.PAPER_CLOSED_LOOP:
        if ident["kind"] == "real":
            assert paper_hz in [u["paper_hz"] for u in t["unmatched"]]
            continue
        ours = by_hz[pairs[paper_hz]["ours_hz"]]
        assert ap.matches(ours, ident), (paper_hz, ours)
        if ident.get("symmetry") == "antisymmetric" and ident["plane"] == "XY":
            assert ours.pitch_share > 0.5                    # the antisymmetric XY pair turns the bus in pitch
    rms = 100 * np.sqrt(np.mean([(r["ours_hz"] / r["paper_hz"] - 1) ** 2 for r in t["pairs"]]))
    assert t["rms_pct"] == pytest.approx(rms, rel=1e-12)
    assert {u["ours"] for u in t["ours_unmatched"]} >= {"rigid yaw"}          # the project's poles the table lacks


def test_a_two_pole_residual_is_recovered_within_one_percent():
    """The issue's case: 0.0478 Hz (zeta 0.30) and 0.0853 Hz (zeta 0.11), 258 and 109 arcsec,
    sampled at 10 Hz from 10 s after the input; a single damped sine cannot tell them apart
    (it reports one frequency between them), the two-component fit returns both within 1 %."""
    from marsis_sim.analysis.metrics import ARCSEC_RAD, fit_damped_sine, fit_damped_sines
    t = np.arange(0.0, 68.0, 0.1)
    comps = [(0.0478, 0.30, 258.0, 0.4), (0.0853, 0.11, 109.0, -1.1)]
    x = np.zeros_like(t)
    for f, z, a, ph in comps:
        wn = 2 * np.pi * f
        x += a * ARCSEC_RAD * np.exp(-z * wn * t) * np.cos(wn * np.sqrt(1 - z * z) * t + ph)
    fit = fit_damped_sines(t, x, [(0.05, 0.25), (0.09, 0.15)])
    for (f, z, a, _), c in zip(comps, fit):
        assert c.natural_frequency_hz == pytest.approx(f, rel=0.01)
        assert c.damping == pytest.approx(z, rel=0.01)
        assert c.amplitude / ARCSEC_RAD == pytest.approx(a, rel=0.01)
    one = fit_damped_sine(t, x)
    assert all(abs(one.natural_frequency_hz / f - 1) > 0.05 for f, *_ in comps)


def test_the_residual_components_are_the_linear_models_poles(veh):
    """The modal decomposition of the free response: each component is a pole of the sampled
    loop (mapped to continuous time: within 1 % of a continuous closed-loop pole; the 10 Hz
    sampling moves them a little), their sum is the signal (those above 0.1 % of the largest:
    to 0.2 % of its peak), and a fit of the signal gives them back."""
    from marsis_sim.analysis import audit_poles as ap
    from marsis_sim.analysis.audit import doublet
    from marsis_sim.analysis.metrics import ARCSEC_RAD, fit_damped_sines
    r = ap.linear_residual(veh, KP, KD, 0.1, 100.0, doublet(), 32.0)
    poles = ap.closed_loop_modes(veh, KP, KD)
    for c in r["components"][:2]:
        assert min(abs(p.frequency_hz / c["frequency_hz"] - 1) for p in poles) < 1e-2
    y = ap.component_signal(r["components"], r["t_s"] - r["t_s"][0]) * ARCSEC_RAD
    assert np.abs(y - r["pitch_rad"]).max() < 2e-3 * np.abs(r["pitch_rad"]).max()     # the components are the signal
    fit = fit_damped_sines(r["t_s"], r["pitch_rad"], [(c["frequency_hz"], c["damping"]) for c in r["components"][:2]])
    for c in r["components"][:2]:
        assert min(abs(f.natural_frequency_hz / c["frequency_hz"] - 1) for f in fit) < 1e-2


def test_the_pitch_mode_sweep_selects_the_pitch_mode(veh):
    """At every gain scale the selected pole is the dipoles' antisymmetric first bending in
    X-Y, its bus rotation mostly pitch (the old sweep took roll and yaw modes at 7 of 13)."""
    from marsis_sim.analysis import audit_poles as ap
    sweep = ap.pitch_mode_sweep(veh, KP, KD)
    assert len(sweep) == 13
    assert all(x["hz"] is not None and x["pitch_share"] > 0.5 for x in sweep)
    assert all("antisymmetric XY" in x["mode"] or x["mode"] == "rigid pitch" for x in sweep)


def test_the_yaw_residual_is_computed_not_fitted(veh):
    from marsis_sim.analysis import audit_poles as ap
    y = ap.yaw_residual_statement(veh, KP, KD, 1e-17)
    assert y["band_hz"] == pytest.approx([0.1, 0.15])
    assert all(0.1 <= b["hz"] <= 0.15 for b in y["poles_in_band"])
    assert {b["axis"] for b in y["yaw_poles_at_table3_gains"]} <= {"yaw"}


def test_the_mass_budget_is_a_body_that_can_exist():
    """Every item's own inertia and the total are a rigid body's; the masses are the public
    figures (439 kg bus and 116 kg payload, JPL; 100 kg of propellant left, our assumption);
    the second moments fit in the bus box. The old typed bus (1217 / 1000 / 1414 kg m^2 for
    1000 kg in the 1.5 x 1.4 x 1.8 m box) did not."""
    from marsis_sim.physics.vehicle.mass_budget import box_allows, is_rigid_body_inertia, load_budget
    b = load_budget(CONFIG / "mass_budget.yaml")
    assert b.mass_kg == pytest.approx(439.0 + 116.0 + 100.0, abs=1e-9)
    for it in b.items:
        assert is_rigid_body_inertia(it.own_inertia_kgm2), it.name
    J = b.inertia_kgm2()
    assert is_rigid_body_inertia(J) and np.all(np.linalg.eigvalsh(J) > 0)
    np.testing.assert_allclose(J, sum(i.inertia_about(b.com_m) for i in b.items), rtol=1e-12)
    inside = [i for i in b.items if np.all(np.abs(i.center_m) <= [0.75, 0.7, 0.9])]
    from marsis_sim.physics.vehicle.mass_budget import Budget
    box = Budget(tuple(inside))
    assert box_allows(box.inertia_kgm2(), box.mass_kg, [1.5, 1.4, 1.8])
    old = np.diag([1217.262, 1000.0, 1413.874])
    assert is_rigid_body_inertia(old) and not box_allows(old, 1000.0, [1.5, 1.4, 1.8])


@pytest.mark.parametrize("change,words", [
    ({"mass_kg": -3.0}, "items.platform.mass_kg = -3.0: allowed a number in (0, 1e5)"),
    ({"shape": "cube"}, "items.platform.shape = 'cube'"),
    ({"size_m": [1.5, -1.4, 1.8]}, "items.platform.size_m"),
    ({"center": [0, 0, 0]}, "unknown key 'items.platform.center'"),
])
def test_a_bad_budget_item_is_named(tmp_path, change, words):
    import yaml
    from marsis_sim.params import ParameterError
    from marsis_sim.physics.vehicle.mass_budget import load_budget
    doc = yaml.safe_load((CONFIG / "mass_budget.yaml").read_text())
    doc["items"]["platform"].update(change)
    f = tmp_path / "b.yaml"
    f.write_text(yaml.safe_dump(doc))
    with pytest.raises(ParameterError, match=None) as e:
        load_budget(f)
    assert words in str(e.value)


def test_the_audit_says_which_calibrated_boom_parameters_sit_on_their_fit_bounds():
    """The booms' calibration pushes EI to its ceiling and the line mass to its floor (below a
    bare tube wall's): the audit lists each such parameter, and only those on a bound."""
    import copy
    from marsis_sim.analysis.audit import bounds_sentence
    from marsis_sim.params import node_parameters
    from marsis_sim.physics.structure.calibration import BOUNDS, fit_bounds_reached
    booms = node_parameters(CONFIG / "booms_calibrated.yaml", "plant")["booms"]
    at = {(x["boom"], x["parameter"], x["which"]) for x in fit_bounds_reached(booms)}
    assert {("dipole", "EI_nm2", "ceiling"), ("dipole", "mass_per_length", "floor")} <= at
    assert not any(p == "hinge_k_about_y" for _, p, _ in at)              # inside its range
    moved = copy.deepcopy(booms)
    moved["dipole"]["EI_nm2"] = 0.5 * BOUNDS["EI_nm2"][1]
    assert ("dipole", "EI_nm2", "ceiling") not in {(x["boom"], x["parameter"], x["which"])
                                                    for x in fit_bounds_reached(moved)}
    s = bounds_sentence({"booms_at_fit_bounds": fit_bounds_reached(booms)})
    assert "dipole EI_nm2 500 at its ceiling 500" in s and "below the bare 0.3 mm tube wall" in s
