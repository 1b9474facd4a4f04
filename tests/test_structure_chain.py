"""The hinged chain: SVD null-space reduction vs an independent direct assembly, the 3-D
chain against analytic limits, and modal participation about the root."""
from dataclasses import replace

import numpy as np
import pytest

from marsis_sim.params import ParameterError, node_parameters
from marsis_sim.physics.structure import analytic
from marsis_sim.physics.structure.beam import Section
from marsis_sim.physics.structure.boom import (BoomParams, Springs, constrained_model, direct_model, plane_models,
                                       frequencies_hz)
from marsis_sim.physics.structure.modal import boom_modes

from conftest import CONFIG


def booms(name, **kw):
    p = node_parameters(CONFIG / "booms_calibrated.yaml", "plant")
    return replace(BoomParams.from_dict(p, name), **kw)


@pytest.mark.parametrize("name", ["dipole", "monopole"])
def test_svd_reduction_equals_direct_assembly(name):
    b = booms(name)
    cm = constrained_model(b)
    f_svd = frequencies_hz(cm.K_r, cm.M_r, 30)
    K, M = direct_model(b)
    f_dir = frequencies_hz(K, M, 30)
    # measured 3.5e-10 (dipole) and 4.6e-10 (monopole): round-off of the null-space projection
    # with 1e9-stiff constraints; 1e-8 leaves a recalibration room while a modelling
    # difference between the two (a hinge or a spring misplaced) is 1e-3 or more
    np.testing.assert_allclose(f_svd, f_dir, rtol=1e-8)
    # a third solver (sparse shift-invert Lanczos, its own convergence tolerance) agrees too
    np.testing.assert_allclose(frequencies_hz(K, M, 20, sparse=True), f_dir[:20], rtol=1e-8)


def test_null_space_properties():
    cm = constrained_model(booms("dipole"))
    n_t = cm.M_t.shape[0]
    assert cm.Phi.shape == (3 * 12 + 3, n_t)              # 12 hinges + root, 3 rows each
    assert np.abs(cm.Phi @ cm.P2).max() < 1e-13            # P2 spans the admissible motions
    np.testing.assert_allclose(cm.P2.T @ cm.P2, np.eye(cm.P2.shape[1]), atol=1e-12)
    assert np.linalg.matrix_rank(cm.Phi @ cm.P1) == cm.P1.shape[1]   # Phi P1 invertible
    assert cm.P2.shape[1] == n_t - cm.Phi.shape[0]


def test_chain_of_stiff_hinges_is_the_continuous_beam():
    # a 3-D 13-segment chain with rigid hinges and a clamped root = uniform cantilever
    sec = Section.tube_from_stiffness(300.0, 0.0125, 0.25, 0.1, rotary_inertia=False)
    b = BoomParams("t", 20.0, 13, 4, sec, Springs(1e9, 1e9, 1e9), Springs(1e9, 1e9, 1e9))
    m = boom_modes(b, 8, root="clamped")
    bend = [f for f, k in zip(m.frequencies_hz, m.kind) if k == "bending_y"][:3]
    exact = analytic.frequency_hz(analytic.clamped_free(3), 20.0, 300.0, 0.1)
    np.testing.assert_allclose(bend, exact, rtol=1e-5)
    # and soft root springs about z on the 3-D chain follow the spring-root equation
    kz = 100.0
    b2 = replace(b, root=Springs(1e9, 1e9, kz))
    m2 = boom_modes(b2, 8)
    bend2 = [f for f, k in zip(m2.frequencies_hz, m2.kind) if k == "bending_y"][:3]
    exact2 = analytic.frequency_hz(analytic.spring_root_free(kz * 20.0 / 300.0, 3), 20.0, 300.0, 0.1)
    np.testing.assert_allclose(bend2, exact2, rtol=1e-5)
    # the x-z plane too: its bending (about y) is the cantilever's, and a soft root spring
    # about y (not z) lowers it alone, by the same equation
    bend_z = [f for f, k in zip(m.frequencies_hz, m.kind) if k == "bending_z"][:3]
    np.testing.assert_allclose(bend_z, exact, rtol=1e-5)
    m3 = boom_modes(replace(b, root=Springs(1e9, kz, 1e9)), 8)
    bz3 = [f for f, k in zip(m3.frequencies_hz, m3.kind) if k == "bending_z"][:3]
    by3 = [f for f, k in zip(m3.frequencies_hz, m3.kind) if k == "bending_y"][:3]
    np.testing.assert_allclose(bz3, exact2, rtol=1e-5)
    np.testing.assert_allclose(by3, exact, rtol=1e-5)


def test_modes_are_mass_normalised_and_participation_is_consistent():
    b = booms("dipole")
    cm = constrained_model(b)
    m = boom_modes(b, cm.K_r.shape[0])                     # all modes
    np.testing.assert_allclose(m.shapes[:, :20].T @ cm.M_t @ m.shapes[:, :20], np.eye(20), atol=1e-10)
    assert m.rigid_mass[0, 0] == pytest.approx(b.mass_kg, rel=1e-12)
    # inertia of the boom about its root, transverse: m L^3 / 3 + the hinge masses at i L / 13
    # (+ the thin tube's rotary part, r^2/2 relative, ~4e-7 here)
    x_h = np.arange(1, 13) * 20.0 / 13
    J = b.section.mass_per_length_kg_m * 20.0**3 / 3 + b.hinge_mass_kg * np.sum(x_h**2)
    assert b.hinge_mass_kg > 0
    assert m.rigid_mass[5, 5] == pytest.approx(J, rel=1e-6)
    assert m.rigid_mass[4, 4] == pytest.approx(J, rel=1e-6)            # about y: the x-z plane
    # complete set: effective masses add up to the rigid mass less what the fixed root node carries
    total = m.effective_mass.sum(axis=0)
    assert np.all(total <= np.diag(m.rigid_mass) * (1 + 1e-9))
    assert total[1] / m.rigid_mass[1, 1] > 0.98 and total[5] / m.rigid_mass[5, 5] > 0.9999
    assert total[2] / m.rigid_mass[2, 2] > 0.98 and total[4] / m.rigid_mass[4, 4] > 0.9999
    # the first bending pair carries most of the transverse mass, in its own plane only
    frac = m.effective_mass_fraction
    assert frac[0, 1] > 0.5 and frac[0, 2] < 1e-12 and frac[1, 2] > 0.5


def test_cantilever_effective_mass_fractions():
    # uniform clamped cantilever: 61.31 %, 18.83 %, 6.47 % of the mass in its first three modes
    sec = Section.tube_from_stiffness(300.0, 0.0125, 0.25, 0.1, rotary_inertia=False)
    b = BoomParams("t", 20.0, 1, 80, sec, Springs(1, 1, 1), Springs(1, 1, 1))
    m = boom_modes(b, 12, root="clamped")
    fy = [fr for fr, k in zip(m.effective_mass_fraction[:, 1], m.kind) if k == "bending_y"]
    np.testing.assert_allclose(fy[:3], [0.6131, 0.1883, 0.0647], atol=2e-4)
    fz = [fr for fr, k in zip(m.effective_mass_fraction[:, 2], m.kind) if k == "bending_z"]
    np.testing.assert_allclose(fz[:3], [0.6131, 0.1883, 0.0647], atol=2e-4)


def test_bad_boom_parameters_name_the_field():
    p = node_parameters(CONFIG / "booms.yaml", "plant")
    p["booms"]["dipole"]["EI_nm2"] = -5.0
    with pytest.raises(ParameterError, match=r"booms.dipole.EI_nm2.*allowed range"):
        BoomParams.from_dict(p, "dipole")
    del p["booms"]["dipole"]["hinge"]["z_over_y_ratio"]
    p["booms"]["dipole"]["EI_nm2"] = 300.0
    with pytest.raises(ParameterError, match="booms.dipole.hinge.z_over_y_ratio"):
        BoomParams.from_dict(p, "dipole")


@pytest.mark.parametrize("booms_file", ["booms_calibrated.yaml", "booms_paper_replica.yaml"])
@pytest.mark.parametrize("root", ["spring", "clamped"])
def test_plane_by_plane_modes_are_the_whole_models(booms_file, root):
    """The modes solved plane by plane (axial, torsion and the two bending planes, which a
    straight boom's matrices never couple: each reduced by the SVD null space of its own
    constraints) against one eigen-solution of the whole reduced model: the same frequencies
    (measured to 8e-10 relative), shapes, participation and kinds; and the planes' reduced
    matrices are the whole one's, up to the null-space basis (the same traces)."""
    from marsis_sim.physics.structure.boom import plane_models
    from marsis_sim.physics.structure.modal import whole_boom_modes
    p = node_parameters(CONFIG / booms_file, "plant")
    for name in ("dipole", "monopole"):
        b = BoomParams.from_dict(p, name)
        planes = plane_models(b, root)
        cm = constrained_model(b, root)
        assert sorted(np.concatenate([pl.dofs for pl in planes]).tolist()) == list(range(cm.M_t.shape[0]))
        assert sum(pl.M_r.shape[0] for pl in planes) == cm.M_r.shape[0]
        np.testing.assert_allclose(sum(np.trace(pl.M_r) for pl in planes), np.trace(cm.M_r), rtol=1e-12)
        np.testing.assert_allclose(sum(np.trace(pl.K_r0) for pl in planes), np.trace(cm.K_r), rtol=1e-12)
        a, w = boom_modes(b, 20, root), whole_boom_modes(b, 20, root)
        np.testing.assert_allclose(a.frequencies_hz, w.frequencies_hz, rtol=5e-9)
        np.testing.assert_allclose(a.shapes, w.shapes, rtol=0, atol=1e-8 * np.abs(w.shapes).max())
        np.testing.assert_allclose(a.participation, w.participation, rtol=0,
                                   atol=1e-8 * np.abs(w.participation).max())
        assert a.kind == w.kind
        assert {"bending_y", "bending_z"} <= set(a.kind)


def test_a_dispersion_of_the_bending_springs_reuses_the_other_planes_solutions():
    """Booms that differ only in their bending root springs share the axial and torsion planes'
    eigen-solutions (solved once per process), and their modes are those of a boom solved from
    nothing: the cache changes no number (bit for bit against the uncached planes)."""
    from marsis_sim.physics.structure import modal
    from marsis_sim.physics.structure.boom import chain_mass, low_modes
    base = booms("dipole")
    modal._plane_modes.cache_clear()
    for f in (0.9, 0.95, 1.05):
        b = replace(base, root=replace(base.root, about_y=base.root.about_y * f, about_z=base.root.about_z * f))
        m = boom_modes(b, 20)
        M_t = chain_mass(b)[0]
        lam, phi = [], []
        for pl in plane_models(b):
            w, v = low_modes(pl.K_r0, pl.M_r, min(20, pl.M_r.shape[0]))
            full = np.zeros((M_t.shape[0], w.size))
            full[pl.dofs] = pl.P2 @ v
            lam.append(w)
            phi.append(full)
        lam = np.concatenate(lam)
        order = np.argsort(lam, kind="stable")[:20]
        assert np.array_equal(m.frequencies_hz, np.sqrt(np.clip(lam[order], 0.0, None)) / (2 * np.pi))
        assert np.array_equal(m.shapes, modal.sign_convention(np.hstack(phi)[:, order]))
    info = modal._plane_modes.cache_info()
    assert (info.hits, info.misses) == (4, 8)      # axial and torsion once; bending twice per boom
