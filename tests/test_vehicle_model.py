"""The integrated vehicle: hybrid coordinates against an independent full assembly, its
free-free spectrum and labels, the derived bus values, and the state-space model."""
import numpy as np
import pytest

from marsis_sim.physics.vehicle.assembly import full_assembly_frequencies_hz
from marsis_sim.physics.vehicle.derive import bus_inertia_for_rigid_inertia, closed_loop_inertia
from marsis_sim.physics.vehicle.modes import free_free_eigen, vehicle_modes
from marsis_sim.physics.vehicle.statespace import closed_loop, export_npz, pd_gain, poles, state_space

from conftest import CONFIG, ROOT, vehicle

REF = __import__("yaml").safe_load((CONFIG / "paper_reference.yaml").read_text())
GAINS = REF["table3_control_gains"]
KP = np.array([GAINS[a]["kp_nm_per_rad"] for a in ("roll", "yaw", "pitch")])
KD = np.array([GAINS[a]["kd_nms_per_rad"] for a in ("roll", "yaw", "pitch")])


@pytest.fixture(scope="module")
def veh():
    return vehicle()


def test_hybrid_model_equals_the_full_assembly_for_the_modes_kept(veh):
    """Measured: 2.3e-8 over the 31 lowest flexible modes with 20 modes per boom (the
    truncated boom modes lie above 14 Hz); the issue asks for 1e-5."""
    f_full = full_assembly_frequencies_hz(veh.params, 40)
    f_hyb, _ = free_free_eigen(veh, 40)
    assert np.all(f_full[:9] < 1e-5) and np.all(f_hyb[:9] < 1e-5)
    np.testing.assert_allclose(f_hyb[9:40], f_full[9:40], rtol=1e-6)
    assert f_full[9] > 0.07                              # the first flexible mode is there


def test_full_assembly_is_independent_of_the_reference_point():
    """Moving the bus and every root by the same offset changes nothing physical (measured
    2e-10 with the Rayleigh quotients, on the Zen and SkylakeX BLAS kernels alike; the
    shift-invert eigenvalues alone differed by 1.0e-7 on SkylakeX, past this test's old 1e-7)."""
    from dataclasses import replace
    v = vehicle()
    p = v.params
    shift = np.array([0.3, -0.2, 0.1])
    moved = replace(p, bus_com_bus_m=p.bus_com_bus_m + shift,
                    mounts=tuple(replace(m, root_bus_m=m.root_bus_m + shift) for m in p.mounts))
    np.testing.assert_allclose(full_assembly_frequencies_hz(moved, 20)[9:],
                               full_assembly_frequencies_hz(p, 20)[9:], rtol=5e-9)


def test_nine_zero_modes_then_labelled_flexible_modes(veh):
    modes = vehicle_modes(veh, 12)
    kinds = [m.kind for m in modes[:9]]
    assert kinds.count("rigid") == 6 and kinds.count("wheel") == 3
    flex = modes[9:]
    assert all(m.kind == "flexible" and m.frequency_hz > 0.07 for m in flex)
    # the dipole pair in the pitch (XY) plane: symmetric couples translation, antisymmetric pitch
    xy = [m for m in flex[:4] if m.plane == "XY"]
    assert {(m.symmetry, m.bus_axis) for m in xy} == {("symmetric", "translation"),
                                                       ("antisymmetric", "pitch")}
    xz = [m for m in flex[:4] if m.plane == "XZ"]
    assert {(m.symmetry, m.bus_axis) for m in xz} == {("symmetric", "translation"),
                                                       ("antisymmetric", "yaw")}
    # the symmetric modes stay at the fixed-interface (Table 2 cantilever-like) values:
    # a 655 kg bus barely recoils under 2 x 1.3 kg of boom
    sym = min(m.frequency_hz for m in xy if m.symmetry == "symmetric")
    f_boom = veh.blocks[0].modes.frequencies_hz[0]
    assert sym == pytest.approx(f_boom, rel=2e-3) and sym > f_boom


def test_the_sets_buses_are_computed_from_the_mass_budget_never_typed():
    """vehicle.yaml (predictive) holds the budget's bus, vehicle_calibrated.yaml the budget's
    with its mass spread in X-Y to fit the paper's 0.0835 Hz open-loop bus oscillation, both as
    `marsis budget` computes them now; the calibrated set meets it, the predictive set was not
    tuned to it; the flight software's inertia files are each set's vehicle."""
    from marsis_sim.physics.vehicle.bus_sets import FSW_FILES, buses, target_hz
    MEASURED_HZ = target_hz()
    assert MEASURED_HZ == REF["published_results"]["open_loop"]["bus_oscillation_hz"] == 0.0835
    from marsis_sim.physics.vehicle.mass_budget import load_budget
    budget = load_budget(CONFIG / "mass_budget.yaml")
    bs, info = buses(budget)
    for name in ("predictive", "calibrated"):
        p = vehicle(name).params
        assert p.set_name == name
        assert p.bus_mass_kg == pytest.approx(bs[name].mass_kg, rel=1e-9)
        np.testing.assert_allclose(p.bus_com_bus_m, bs[name].com_m, atol=1e-6)
        np.testing.assert_allclose(p.bus_inertia_kgm2, bs[name].inertia_kgm2, rtol=0, atol=1e-5)
    cal = next(m for m in vehicle_modes(vehicle("calibrated"), 12) if m.bus_axis == "pitch")
    assert cal.frequency_hz == pytest.approx(MEASURED_HZ, rel=1e-6)
    assert (cal.symmetry, cal.plane) == ("antisymmetric", "XY")
    pred = next(m for m in vehicle_modes(vehicle("predictive"), 12) if m.bus_axis == "pitch")
    assert abs(pred.frequency_hz / MEASURED_HZ - 1) > 0.1          # the budget alone: no frequency used
    # what the calibration took, and that no budget allows it
    assert info["factor"] > 5 and not info["realisable"]
    assert info["calibrated_kgm2"] > 2 * info["max_realisable_kgm2"]
    import yaml
    for name, fname in FSW_FILES.items():
        sc = yaml.safe_load((CONFIG / fname).read_text())["/**"]["ros__parameters"]["spacecraft"]
        assert sc["model_set"] == name
        np.testing.assert_allclose(np.reshape(sc["inertia_kgm2"], (3, 3)), vehicle(name).inertia_kgm2, rtol=0, atol=1e-5)
    # the yaw relation of Table 3 / Table 4 would need less than the dipoles alone carry
    j_yaw = closed_loop_inertia(KP[1], REF["table4_closed_loop_pole_hz"])
    assert j_yaw == pytest.approx(341.90, abs=0.01)
    assert bus_inertia_for_rigid_inertia(vehicle(), "yaw", j_yaw) < 0


def test_rigid_inertia_adds_the_booms_by_the_parallel_axis_theorem(veh):
    """Closed form for a uniform boom is close; the model carries hinge masses too."""
    m_d = veh.params.booms["dipole"].mass_kg
    L, r = 20.0, 0.75
    booms_about_z = veh.inertia_kgm2[2, 2] - veh.params.bus_inertia_kgm2[2, 2]
    uniform = 2 * m_d * (L**2 / 3 + r * L + r**2)
    assert booms_about_z == pytest.approx(uniform + 10.4, rel=0.05)   # + the monopole
    assert veh.mass_kg == pytest.approx(655.0 + 2 * m_d + veh.params.booms["monopole"].mass_kg, rel=1e-12)


def test_state_space_poles_equal_the_free_free_modes(veh, tmp_path):
    lin = state_space(veh)
    f_ff, _ = free_free_eigen(veh, 30)
    f_ss = np.array([p.frequency_hz for p in poles(state_space(veh, damping_ratio=0.0).sys)])
    np.testing.assert_allclose(f_ss[:21], f_ff[9:30], rtol=1e-8)
    assert lin.sys.nstates == 2 * (3 + veh.n_modes) + 3
    export_npz(lin, tmp_path / "ss.npz")
    d = np.load(tmp_path / "ss.npz")
    np.testing.assert_array_equal(d["A"], lin.sys.A)
    assert list(d["outputs"][:3]) == ["theta_x", "theta_y", "theta_z"]


def test_closed_loop_rigid_poles_are_the_pd_loops_on_the_rigid_inertias(veh):
    """A rigid closed-loop pole is the axis's PD loop on the vehicle's inertia about it:
    ``wn = sqrt(Kp / J)`` (roll couples only weakly to the monopole)."""
    from marsis_sim.physics.vehicle.pole_modes import pole_modes
    lin = state_space(veh)
    cl = closed_loop(lin, pd_gain(lin, KP, KD, veh.wheel_axes))
    roll = [p for p in pole_modes(cl, veh, lin.n_modes) if p.kind == "rigid" and p.axis == "roll"]
    wn = np.sqrt(KP[0] / veh.inertia_kgm2[0, 0]) / (2 * np.pi)
    assert len(roll) == 1 and roll[0].frequency_hz == pytest.approx(wn, rel=5e-3)
    assert all(p.damping > 0 for p in poles(cl))                     # stable


def test_sampled_loop_is_close_to_the_continuous_loop_at_10_hz(veh):
    lin = state_space(veh)
    K = pd_gain(lin, KP, KD, veh.wheel_axes)
    pc = [p.frequency_hz for p in poles(closed_loop(lin, K)) if p.frequency_hz < 0.2]

    zc = np.array([p.damping for p in poles(closed_loop(lin, K)) if p.frequency_hz < 0.2])

    def nearest(dt):     # modes above Nyquist alias in the sampled loop: match each pole
        pd = np.array([p.frequency_hz for p in poles(closed_loop(lin, K, dt))])
        return np.array([pd[np.argmin(abs(pd - f))] for f in pc])
    light = zc < 0.3     # the lightly damped poles to 1 %; the heavily damped (faster) ones to 6 %
    np.testing.assert_allclose(nearest(0.1)[light], np.array(pc)[light], rtol=0.01)
    np.testing.assert_allclose(nearest(0.1), pc, rtol=0.06)
    # and a sampled loop at 2 s is visibly different (the test can tell)
    assert np.max(np.abs(nearest(2.0) / pc - 1)) > 0.05


def test_paper_replica_set_is_the_fit_and_is_labelled():
    """The non-physical set: its bus is what the free fit gives (refit here), it brings the
    first four integrated modes within 2 % of Table 2 where the predictive set misses by 11 %,
    and its RMS over the column (19.8 %) is the best any bus gives these booms."""
    from marsis_sim.physics.vehicle.derive import fit_bus_to_spectrum
    rep = vehicle("paper_replica")
    assert rep.params.set_name == "paper_replica"
    assert rep.params.booms["dipole"].elements_per_segment == 1            # the coarse booms
    target = np.array(REF["table2_frequencies_hz"]["integrated_spacecraft"][9:])
    m, J, f_fit = fit_bus_to_spectrum(rep, target, [1000.0, 1200.0, 1000.0, 1400.0])
    f, _ = free_free_eigen(rep, 29)
    err = f[9:] / target - 1
    # the optimum lies in a flat valley: the mass and J_xx are fixed by the fit (measured 0.03 %
    # and 0.3 % apart between machines), J_yy and J_zz only in sum (0.5 %), each one moving by
    # ~3 % for an RMS change of 2e-5; the stored set is that optimum to within 1e-4 of RMS
    Js = np.diag(rep.params.bus_inertia_kgm2)
    assert m == pytest.approx(rep.params.bus_mass_kg, rel=5e-3)
    assert J[0] == pytest.approx(Js[0], rel=0.01)
    assert J[1] + J[2] == pytest.approx(Js[1] + Js[2], rel=0.01)
    assert abs(np.sqrt(np.mean((f_fit / target - 1) ** 2)) - np.sqrt(np.mean(err**2))) < 1e-4
    assert np.all(np.abs(err[:4]) < 0.02)
    assert np.sqrt(np.mean(err**2)) == pytest.approx(0.198, abs=0.002)
    phys, _ = free_free_eigen(vehicle(), 29)
    assert np.abs(phys[9] / target[0] - 1) > 0.10
    assert rep.params.bus_mass_kg < 10.0                     # what it takes: a 4 kg bus


def test_mode_shapes_have_one_sign_whatever_the_blas_threads(tmp_path):
    """An eigen-solver returns a mode with either sign, and which can depend on the rounding
    of the linear algebra (its thread count): the sign convention makes two builds of a boom,
    one BLAS thread and two, the same modes to round-off, not the same up to signs."""
    import os
    import subprocess
    import sys
    code = ("import sys, numpy as np; sys.path[:0] = sys.argv[2:]\n"
            "from conftest import plant_params\n"
            "from marsis_sim.physics.vehicle.model import VehicleParams\n"
            "from marsis_sim.physics.structure.modal import boom_modes\n"
            "vp = VehicleParams.from_dict(plant_params())\n"
            "np.save(sys.argv[1], np.hstack([boom_modes(b, 20).shapes for b in vp.booms.values()]))\n")
    import marsis_sim
    pkg = str(__import__("pathlib").Path(marsis_sim.__file__).resolve().parents[1])
    shapes = []
    for threads in ("1", "2"):
        f = tmp_path / f"phi_{threads}.npy"
        env = dict(os.environ, OPENBLAS_NUM_THREADS=threads, OMP_NUM_THREADS=threads)
        subprocess.run([sys.executable, "-c", code, str(f), pkg, str(ROOT / "tests")], check=True, env=env,
                       timeout=120)
        shapes.append(np.load(f))
    scale = np.abs(shapes[0]).max(axis=0)
    assert np.abs(shapes[0] - shapes[1]).max(axis=0).max() / scale.max() < 1e-9
    np.testing.assert_allclose(shapes[0], shapes[1], rtol=0, atol=1e-9 * scale.max())
