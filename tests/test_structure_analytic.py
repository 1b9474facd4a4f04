"""Boom structural model against beam theory: Table 1, convergence, springs, tip mass."""
import numpy as np
import pytest

from marsis_sim.params import load_yaml
from marsis_sim.physics.structure import analytic
from marsis_sim.physics.structure.modal import fe_mode_coefficients

from conftest import CONFIG

TABLE1 = load_yaml(CONFIG / "paper_reference.yaml")["table1_mode_coefficients"]


def test_table1_roots_match_every_printed_digit():
    # the paper rounds some values and truncates others (7.854757 -> 7.8547, 14.137165 ->
    # 14.1371), so agreement is to one unit of the last printed digit
    for computed, printed in ((analytic.clamped_free(4), TABLE1["fixed_free"]),
                              (analytic.free_free(4), TABLE1["free_free"])):
        assert np.all(np.abs(computed - np.array(printed)) < 1e-4)

    # and they are roots to machine precision
    for lam in analytic.clamped_free(4):
        assert abs(1 + np.cos(lam) * np.cosh(lam)) / np.cosh(lam) < 1e-14
    for lam in analytic.free_free(4):
        assert abs(1 - np.cos(lam) * np.cosh(lam)) / np.cosh(lam) < 1e-14


def test_paper_ratio_free_free_over_clamped():
    ratio = (analytic.free_free(1)[0] / analytic.clamped_free(1)[0]) ** 2
    assert ratio == pytest.approx(6.364, abs=1e-3)        # the paper's 6.364/1 (6.36325)


@pytest.mark.parametrize("root,exact", [("clamped", analytic.clamped_free(4)),
                                        ("free", analytic.free_free(4))])
def test_finite_elements_converge_at_h4_to_table1(root, exact):
    err = {n: np.abs(fe_mode_coefficients(n, root) / exact - 1) for n in (10, 20, 80)}
    # frequency error ~ h^4: halving h divides it by ~16 (order between 3.7 and 4.3)
    order = np.log2(err[10][1:] / err[20][1:])
    assert np.all((order > 3.7) & (order < 4.3)), order
    assert np.all(err[80] < 1e-6), err[80]


@pytest.mark.parametrize("kappa", [0.1, 1.0, 5.0, 30.0, 300.0])
def test_root_spring_cantilever_matches_frequency_equation(kappa):
    exact = analytic.spring_root_free(kappa, 4)
    fe = fe_mode_coefficients(60, "spring", kappa=kappa)
    np.testing.assert_allclose(fe, exact, rtol=2e-6)
    # and it lies between pinned-free and clamped-free
    assert analytic.clamped_free(1)[0] > exact[0]


@pytest.mark.parametrize("mu", [0.2, 1.0, 5.0])
def test_tip_mass_cantilever_matches_frequency_equation(mu):
    exact = analytic.clamped_tip_mass(mu, 4)
    fe = fe_mode_coefficients(60, "clamped", tip_mass_ratio=mu)
    np.testing.assert_allclose(fe, exact, rtol=2e-6)
    assert exact[0] < analytic.clamped_free(1)[0]       # the mass lowers the fundamental
