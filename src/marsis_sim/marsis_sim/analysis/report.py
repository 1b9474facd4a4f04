"""``marsis report [--out DIR] [--rerun]``: the paper beside the project, in one Markdown file.

It runs the paper's four scenarios as ROS runs (nodes as processes, progress shown), or
reuses their bags from an earlier report in the same directory, analyses the bags
(:mod:`.run_metrics`), draws the figures (:mod:`.plots`) and adds the model-side numbers of
``marsis audit`` (modes, closed-loop poles, bounds). Every published number (Tables 1-4 and
the numbers in the text, from ``ros_ws/config/paper_reference.yaml``) gets a row: the paper's
value, the project's, the difference, the verdict, and why where they disagree.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..params import DEFAULT_SET, config_dir, node_parameters
from ..physics.structure import analytic
from ..physics.structure.report import reference
from .audit import audit, bounds_sentence, format_value
from .plots import plot_runs
from .run_metrics import Thresholds, analyze, series_from_bag

#: the set the paper's scenarios run (its bus fitted to the paper's 0.0835 Hz) and the mass budget's
PAPER_SET, BUDGET_SET = "calibrated", DEFAULT_SET
SCENARIOS = ("paper_open_loop_flex_2pct", "paper_closed_loop_flex_2pct", "paper_closed_loop_flex_5pct",
             "paper_closed_loop_rigid")
#: the same runs on the mass budget's bus, side by side with the paper's
PREDICTIVE_SCENARIOS = tuple(n.replace("paper_", "predictive_") for n in SCENARIOS[:3])
ROLES = ("open_2pct", "closed_2pct", "closed_5pct")
AGREE, CLOSE = 0.02, 0.10          # relative difference of an 'agrees' and a 'close' verdict
SECTIONS = ("Table 1", "Table 2", "Table 3", "Table 4", "Text")


@dataclass
class Line:
    section: str
    item: str
    paper: float | None
    unit: str
    ours: float | None             # the set the paper's scenarios run (PAPER_SET)
    why: str = ""
    replica: float | None = None   # the labelled paper_replica set, where the audit has it
    predictive: float | None = None  # the mass budget's bus (the predictive_* scenarios, the audit)
    tol: float = AGREE            # what 'agrees' means for this row (relative, or absolute for a target of 0)
    target_zero: bool = False     # a derived row (an RMS of differences) that should be 0; paper has none

    def verdict(self) -> str:
        if self.ours is None or (isinstance(self.ours, float) and math.isnan(self.ours)):
            return "not evaluable"
        if self.target_zero:
            d = abs(self.ours)
            return "agrees" if d <= self.tol else ("close" if d <= 5 * self.tol else "differs")
        if self.paper is None:
            return "no published value"
        d = abs(self.ours / self.paper - 1)
        return "agrees" if d <= self.tol else ("close" if d <= CLOSE else "differs")

    def difference(self, value: float | None = None, which: str = "ours") -> str:
        x = getattr(self, which) if value is None else value
        if x is None or self.paper in (None, 0) or self.target_zero or (isinstance(x, float) and math.isnan(x)):
            return ""
        return f"{100 * (x / self.paper - 1):+.2f} %"


def run_or_reuse(out: Path, rerun: bool, show_progress: bool = True) -> dict[str, Path]:
    from ..launch import Scenario, run_scenario
    bags = {}
    scen_dir = config_dir().parent / "scenarios"
    for name in SCENARIOS + PREDICTIVE_SCENARIOS:
        d = out / "bags" / name
        if not rerun and (d / "metadata.yaml").is_file():
            print(f"report: reusing {d}")
            bags[name] = d
            continue
        if d.exists():
            import shutil
            shutil.rmtree(d)
        print(f"report: running {name}")
        res = run_scenario(Scenario.load(scen_dir / f"{name}.yaml", out / "bags"), show_progress=show_progress)
        if res.code >= 128:
            raise Interrupted(res.code, f"report interrupted ({res.message}); the bags so far are kept in {out / 'bags'}")
        if res.code != 0:
            raise RuntimeError(f"scenario {name} failed ({res.message}); its logs are in {res.bag_dir / 'launch'}")
        bags[name] = res.bag_dir
    return bags


def lines_from(aud: dict, runs: dict[str, dict]) -> list[Line]:
    ref = reference()
    out: list[Line] = []
    cf, ff = analytic.clamped_free(4), analytic.free_free(4)
    for j in range(4):
        out.append(Line("Table 1", f"fixed-free mode coefficient a_{j + 1}", ref["table1_mode_coefficients"]["fixed_free"][j],
                        "-", float(cf[j]), tol=1e-4))
        out.append(Line("Table 1", f"free-free mode coefficient a_{j + 1}", ref["table1_mode_coefficients"]["free_free"][j],
                        "-", float(ff[j]), tol=1e-4))
    g = node_parameters(config_dir() / "adcs.yaml", "adcs")["gains"]
    for ax in ("roll", "pitch", "yaw"):
        for k in ("kp_nm_per_rad", "kd_nms_per_rad"):
            out.append(Line("Table 3", f"{ax} {k}", ref["table3_control_gains"][ax][k],
                            "N m/rad" if k.startswith("kp") else "N m s/rad", float(g[ax][k]), tol=1e-9))
    b = aud["bounds"]
    for r in aud["rows"]:
        if not r["item"].startswith("Table"):
            continue
        sec = r["item"].split(" ")[0] + " " + r["item"].split(" ")[1]
        target0 = r["paper"] == 0.0 and r["unit"] == "%"       # an RMS of differences: no paper value
        out.append(Line(sec, r["item"], None if target0 else r["paper"], r["unit"], r["values"].get(PAPER_SET),
                        _why(r["item"], r.get("note", ""), b, aud), tol=1.0 if target0 else AGREE,
                        replica=r["values"].get("paper_replica"), predictive=r["values"].get(BUDGET_SET),
                        target_zero=target0))
    pub = ref["published_results"]
    out.append(Line("Text", "tested 20 m boom, first mode (measured)", pub["tested_boom_first_mode_hz"], "Hz",
                    _first_dipole_mode(), "the boom model is calibrated to Table 2's dipole column, whose first "
                    "mode (0.074665 Hz) is this measurement", predictive=_first_dipole_mode()))
    paper = run_lines(aud, {r: runs[n] for r, n in zip(ROLES, SCENARIOS)}, PAPER_SET)
    budget = run_lines(aud, {r: runs[n] for r, n in zip(ROLES, PREDICTIVE_SCENARIOS)}, BUDGET_SET)
    for a, b in zip(paper, budget):
        a.predictive = b.ours
    out += paper
    order = {s: i for i, s in enumerate(SECTIONS)}
    return sorted(out, key=lambda ln: order.get(ln.section, len(order)))    # stable: rows keep their order


def _pitch_pole(aud: dict, set_name: str, z: int) -> dict | None:
    return next((c for c in aud["residual"][set_name][f"{z}pct"]["components"] if c["mode"] == "rigid pitch"), None)


def run_lines(aud: dict, runs: dict[str, dict], set_name: str) -> list[Line]:
    """The time-domain rows from the recorded runs of one set (``runs``: role -> analysis),
    their explanations computed from that set's audit."""
    pub = reference()["published_results"]
    out = []
    o = runs["open_2pct"]["axes"]["pitch"]
    audit_open = aud["runs"][set_name]["open_2pct"]
    cal = set_name == PAPER_SET
    out.append(Line("Text", "open loop: bus oscillation (2 %)", pub["open_loop"]["bus_oscillation_hz"], "Hz",
                    (o["oscillation"] or {}).get("frequency_hz"), "recorded run, damped-sine fit from 3 s after the "
                    "doublet: the antisymmetric in-plane dipole mode, which the bus's pitch inertia moves; the "
                    f"`{PAPER_SET}` set's bus is fitted to this figure, the `{BUDGET_SET}` set's (the mass budget's) "
                    "is not" if cal else "recorded run (the mass budget's bus)"))
    settle = o["settling_p2p_s"]
    out.append(Line("Text", "open loop: settling to 0.002 deg p-p (2 %)",
                    pub["open_loop"]["settling_to_0p002deg_peak_to_peak_s_2pct_damping"], "s",
                    settle if settle is not None else audit_open["settling_0p002deg_p2p_s"],
                    "the recorded 100 s run ends before it settles; the value is the fitted envelope's "
                    "(marsis audit)" if settle is None else "recorded run"))
    for z in (2, 5):
        m = runs[f"closed_{z}pct"]
        p = m["axes"]["pitch"]
        c = pub["closed_loop"]
        pole = _pitch_pole(aud, set_name, z)
        pole_text = (f"Table 3's gains on this vehicle give a closed-loop pitch pole at {pole['frequency_hz']:.4f} Hz "
                     f"with damping {pole['damping']:.3f} (marsis audit): 1 arcsec from 0.1 deg takes several of its "
                     f"time constants ({1 / (2 * math.pi * pole['frequency_hz'] * pole['damping']):.1f} s each)"
                     if pole else "no rigid pitch pole in the residual (marsis audit)")
        out += [
            Line("Text", f"closed loop {z} %: peak pitch", c["peak_pitch_deg"], "deg", p["peak_error_deg"],
                 "the doublet's 1.98 N m s over the vehicle's pitch inertia; the paper's figure is read off a plot"),
            Line("Text", f"closed loop {z} %: settling to 1 arcsec after the input", c["settling_after_input_end_s"], "s",
                 p["settling_band_s"], pole_text
                 + (f"; not evaluable from the recorded run: {m['not_evaluable']['axes.pitch.settling_band_s']}"
                    if p["settling_band_s"] is None else "")),
            *residual_lines(z, m, aud, c, set_name),
        ]
    y = aud["bounds"]["yaw_residual_0p125hz_by_set"][set_name]
    yaw = runs["closed_2pct"]["axes"]["yaw"]["peak_error_deg"]
    out.append(Line("Text", "closed loop 2 %: the 0.125 Hz residual (the paper: in yaw)",
                    pub["closed_loop"]["residual_oscillation_hz"], "Hz", None,
                    f"the recorded yaw stays at {yaw:.2g} deg (round-off): the vehicle is mirror-symmetric about its "
                    f"X-Y plane and a pitch torque excites no yaw; at Table 3's gains the closed-loop poles within 20 % "
                    f"of 0.125 Hz are " + (", ".join(f"{q['hz']:.4f} Hz ({q['mode']})" for q in y["at_table3_gains"])
                                           or "none") + " (marsis audit)"))
    w = runs["closed_2pct"]["wheels"]["pitch"]
    out += [
        Line("Text", "closed loop 2 %: pitch wheel peak speed", pub["closed_loop"]["pitch_wheel_peak_speed_rpm"], "rpm",
             w["peak_speed_rpm"], "475 rpm x 0.2 kg m^2 = 9.95 N m s, six times the 1.66 N m s the text also "
                                  "states: the two cannot both hold"),
        Line("Text", "closed loop 2 %: pitch wheel momentum change", pub["closed_loop"]["pitch_wheel_momentum_change_nms"],
             "N m s", w["momentum_change_nms"], "the doublet's first pulse alone is 0.33 N m x 6 s = 1.98 N m s"),
    ]
    return out


def residual_lines(z: int, m: dict, aud: dict, pub_closed: dict, set_name: str = PAPER_SET) -> list[Line]:
    """The residual after the doublet as its modal content: the recorded pitch fitted with as
    many damped sines as the linear model has components (from its poles), the largest
    frequency difference between the two, and the structural pole's half-amplitude decay
    beside the paper's."""
    from .metrics import fit_damped_sines
    from .audit_poles import structural_component
    lin = aud["residual"][set_name][f"{z}pct"]["components"][:3]      # natural frequencies (poles)
    t, pitch = m["_series"]
    t_from = m["disturbance"]["end_s"] + 10.0
    sel = t >= t_from
    fit = fit_damped_sines(t[sel], pitch[sel], [(c["frequency_hz"], c["damping"]) for c in lin]) if lin else []
    diff = max((abs(f.natural_frequency_hz / c["frequency_hz"] - 1) for f, c in        # both natural frequencies
                zip(fit, sorted(lin, key=lambda c: c["frequency_hz"]))), default=None)
    st = structural_component(lin)
    near = min(fit, key=lambda f: abs(f.natural_frequency_hz - st["frequency_hz"])) if st and fit else None
    desc = "; ".join(f"{c['frequency_hz']:.4f} Hz, damping {c['damping']:.3f}, {c['amplitude']:.1f} arcsec "
                     f"({c['mode']})" for c in lin)
    return [
        Line("Text", f"closed loop {z} %: residual, recorded fit vs the linear model's poles (natural frequency)", None, "%",
             None if diff is None else 100 * diff, f"the linear model's components: {desc}; the recorded pitch from "
             f"10 s after the input fitted with {len(fit)} damped sines", tol=1.0, target_zero=True),
        Line("Text", f"closed loop {z} %: half-amplitude decay of the structural pole",
             pub_closed["half_amplitude_decay_s"][f"damping_0p0{z}"], "s",
             None if near is None else near.half_amplitude_s,
             "the residual's component that the booms carry, from the recorded fit" + (
                 f" ({st['mode']}, {st['frequency_hz']:.4f} Hz): the loop damps it, where the paper's decays at about "
                 f"the structural damping" if st else ": none in the residual")),
    ]


def _why(item: str, note: str, b: dict, aud: dict) -> str:
    """Why a model-side row of Tables 2 and 4 disagrees (the bounds are ``marsis audit``'s)."""
    if "column, RMS" in item:
        why = ("the converged 13-segment chain fitted to the column (marsis calibrate) cannot follow its "
               "higher modes; the paper_replica set (one lumped element per segment) does")
    elif "integrated mode 1" in item and item[-2:] in ("10", "11", "12", "13") or "open-loop pole" in item:
        why = ("the booms keep their tested 0.0746 Hz and the calibrated bus the paper's 0.0835 Hz oscillation, "
               "which outrank the model's tables; the symmetric modes rise 12 % above the booms' own only with a "
               f"{b['bus_mass_for_12pct_symmetric_rise_kg']:.2f} kg bus")
    elif "integrated" in item:
        why = ("no boom mode of Table 2 lies near it, and with a bus of Mars Express's mass the vehicle's "
               "modes stay near the booms' own (the paper_replica column shows how far tuning goes)")
    elif "closed-loop pole" in item:
        roll = next((r for r in aud["rows"] if r["item"].startswith("Table 4 closed-loop pole, mode 7")), None)
        rel = {s: (roll["values"].get(s) or math.nan) / roll["paper"] - 1 for s in (PAPER_SET, BUDGET_SET)} \
            if roll else {}
        why = ("Table 3's gains with each vehicle's inertia put the rigid roll pole "
               + ", ".join(f"{100 * v:+.0f} % off the paper's ({k})" for k, v in rel.items())
               + f"; 1.44 Hz and 4.2351 Hz as real poles need J = {b['inertia_for_real_pole_1p44hz_pitch_gains_kgm2']:.1f}"
               f" and {b['inertia_for_real_pole_4p2351hz_yaw_gains_kgm2']:.2f} kg m^2")
    else:
        why = ""
    return "; ".join(x for x in (why, note) if x)


def _first_dipole_mode() -> float:
    from ..physics.structure.report import load_booms, solve
    return float(solve(load_booms())["dipole"].frequencies_hz[0])


def markdown(lines: list[Line], figures: list[Path], out: Path, bags: dict[str, Path], aud: dict) -> str:
    n = {v: sum(1 for ln in lines if ln.verdict() == v) for v in ("agrees", "close", "differs", "not evaluable")}
    md = ["# MARSIS: the paper beside the project", "",
          "Generated by `marsis report`. Paper: *Multibody Dynamics Modeling of Segmented Booms of the Mars "
          f"Express Spacecraft* (AAS/AIAA 03-0156). Verdicts are for the `{PAPER_SET}` set, the one the paper's "
          "scenarios run: " + _realism_sentence() + " Beside it, the "
          f"`{BUDGET_SET}` set (the bus of the mass budget, no frequency used to build it; the `predictive_*` "
          "scenarios) with its own difference, and the labelled `paper_replica` set (tuned on purpose to the "
          "paper's tables) where the audit computes it. Model-side numbers come from `marsis audit`, "
          "time-domain numbers from the recorded ROS runs below.", "",
          f"Verdicts ({len(lines)} numbers): {n['agrees']} agree (within {100 * AGREE:g} % unless a row says "
          f"otherwise), {n['close']} close (within {100 * CLOSE:g} %), {n['differs']} differ, "
          f"{n['not evaluable']} not evaluable from the runs (the row says why).", "",
          "Runs: " + ", ".join(f"`{k}` ({Path(v).relative_to(out) if Path(v).is_relative_to(out) else v})"
                               for k, v in bags.items()), ""]
    section = None
    for ln in lines:
        if ln.section != section:
            section = ln.section
            md += ["", f"## {section}", "", f"| item | paper | {PAPER_SET} (the paper's scenarios) | unit | difference "
                   f"| verdict | {BUDGET_SET} (the mass budget's bus) | difference | paper_replica set | why |",
                   "|---|---|---|---|---|---|---|---|---|---|"]
        paper = "- (target 0)" if ln.target_zero else format_value(ln.paper)
        md.append(f"| {ln.item} | {paper} | {format_value(ln.ours)} | {ln.unit} | {ln.difference()} | "
                  f"{ln.verdict()} | {format_value(ln.predictive)} | {ln.difference(which='predictive')} | "
                  f"{format_value(ln.replica)} | {ln.why if ln.verdict() != 'agrees' else ''} |")
    b = aud["bounds"]
    md += ["", "## Bounds: why some numbers cannot be met by physical parameters", "",
           f"- Bus mass that lifts the symmetric dipole pair 12 % above its cantilever value: "
           f"{b['bus_mass_for_12pct_symmetric_rise_kg']:.2f} kg (Mars Express at the MARSIS phase: about 655 kg).",
           f"- The two dipoles carry {b['booms_about_yaw_kgm2']:.1f} kg m^2 about yaw ({b['fitted_hinge_masses_kgm2']:.1f} "
           f"of it in the fitted hinge masses, the bare tubes {b['bare_tubes_kgm2']:.1f}); the paper's gains and pole "
           f"imply {b['paper_yaw_inertia_kgm2']:.2f} kg m^2 for the whole vehicle.",
           f"- No rigid inertia reaches the paper's 0.2 deg peak with Table 3's gains and this doublet: the largest "
           f"is {b['rigid_peak_pitch']['max_peak_pitch_deg']:.4f} deg, at J = "
           f"{b['rigid_peak_pitch']['at_inertia_kgm2']:.0f} kg m^2.",
           f"- Wheel: 1.66 N m s = {b['wheel_rpm_for_1p66nms']:.1f} rpm; 475 rpm = {b['wheel_nms_for_475rpm']:.2f} N m s.",
           *([f"- {bounds_sentence(b)[0].upper()}{bounds_sentence(b)[1:]}."] if bounds_sentence(b) else []),
           "", "## Figures", ""]
    for f in figures:
        md += [f"![{f.stem}]({f.relative_to(out)})", ""]
    return "\n".join(md)


def _realism_sentence() -> str:
    from ..bag.run_record import describe_vehicle
    from ..params import plant_parameters
    from ..physics.vehicle.bus_sets import realism
    return describe_vehicle(realism(plant_parameters(PAPER_SET))) + "."


def write_report(out: str | Path, rerun: bool = False, show_progress: bool = True) -> Path:
    """Write ``out/report.md``; prints what each part cost (the runs, the audit, the figures)."""
    import time
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    cost = {}
    t = time.perf_counter()
    bags = run_or_reuse(out, rerun, show_progress)
    runs = {}
    for name, d in bags.items():
        th = Thresholds(fit_delay_s=3.0) if "open_loop" in name else Thresholds()
        from ..bag.dataset import open_bag
        series = series_from_bag(open_bag(d))
        runs[name] = analyze(series, th)
        runs[name]["_series"] = (series.t_s, series.euler_rad[:, 1])     # the residual's fit (below)
    cost["the seven runs and their analysis"], t = time.perf_counter() - t, time.perf_counter()
    print("report: model-side numbers (marsis audit)")
    aud = audit()
    cost["the audit"], t = time.perf_counter() - t, time.perf_counter()
    figures = plot_runs([bags[n] for n in SCENARIOS[:3]], out / "figures")
    figures += plot_runs([bags[n] for n in PREDICTIVE_SCENARIOS], out / "figures" / BUDGET_SET)
    lines = lines_from(aud, runs)
    f = out / "report.md"
    f.write_text(markdown(lines, figures, out, bags, aud))
    cost["the figures and the tables"] = time.perf_counter() - t
    print("report: " + ", ".join(f"{k} {v:.1f} s" for k, v in cost.items()))
    return f


class Interrupted(Exception):
    def __init__(self, code: int, text: str):
        super().__init__(text)
        self.code = code


def cmd_report(a) -> int:
    try:
        f = write_report(a.out, a.rerun, not a.quiet)
    except Interrupted as exc:
        import sys
        print(f"marsis: {exc}", file=sys.stderr)
        return exc.code
    print(f"wrote {f}")
    return 0
