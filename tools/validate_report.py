#!/usr/bin/python3
"""Runs the validation cases, compares each with its reference data and writes
validation/report/README.md with figures (scripts/validate is the entry point).

    /usr/bin/python3 tools/validate_report.py [--quick] [--jobs 2] [--mpsdem build/mpsdem]

--quick: the spacings of the test suite (about 15 minutes on 2 cores). Without it, also the
paper-resolution Heinrich runs, the time-step study and the 3D Enet & Grilli benchmark (about 5 hours on 2 cores, most of it its three 3D runs).
--convergence: only the spacing convergence study, into validation/report/convergence (its finest
spacing takes many hours). --only KEY[,KEY]: rerun and rebuild only those sections (keys as in main's
sections_def, e.g. standing_wave) in the existing report, keeping the others, their verdicts and the
builds that ran them. Every case runs on one thread, --jobs at a time; each section lists the
exact command that reproduces it.
"""
import argparse
import concurrent.futures as cf
import json
import os
import re
import shlex
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from mpsdem_csv import comments, read_csv  # noqa: E402
from mpsdem_metrics import best_time_shift, curve_errors, first_crossing, fit_damped_cosine, fit_slide_model, harmonic_heights, local_maxima, mean_period, peak, richardson  # noqa: E402
from mpsdem_plot import free_surface_profile, nearest_frames, release_time  # noqa: E402
from mpsdem_vtk import KIND_FLUID, KIND_WALL, read_vtp, series_files  # noqa: E402

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STUDY_STEPS = ("5e-4", "2.5e-4", "1e-4")  # fixed fluid steps of the time-step study, the smallest last
# A step 5 % off the smallest one: its difference from it is the scatter of the comparison (any
# change of the arrangement's history moves the slide this much), reported beside the study.
STUDY_NEIGHBOUR_STEP = "1.05e-4"
HEINRICH_COARSE = ["numerics.spacing=0.02", "time.dt=", "time.cfl=0.2", "time.dt_max=5e-4"]
# Spacing convergence: each spacing half the last. The slide's step limit is l0 / 20 s (so that the
# density term's gamma, 0.25, and the CFL number are the same at every spacing), to 1.0 s after the
# release; l0 = 0.005 m (141,702 particles) takes several hours on one thread and may be stopped
# early (mpsdem stops cleanly on SIGTERM): the report uses the time it reached.
CONVERGENCE_SLIDE = (0.04, 0.02, 0.01, 0.005)
CONVERGENCE_DAM_BREAK = (0.0073, 0.00365, 0.001825)  # L/20, L/40, L/80
COLLISIONS = ((0.2, 1.0), (0.5, 1.0), (0.9, 1.0), (0.5, 2.0))  # (e, target over striker mass), as the C++ test
DRY_3D = (("box_3d.toml", 0.27), ("box_3d.toml", 0.36), ("wedge_3d.toml", 0.27))  # as the C++ test
BLOCK_ON_FLOOR_WINDOW = (1.0, 2.0)  # s: as tests/support/block_on_floor.hpp
STANDING_WAVE_FINE = ["numerics.spacing=0.005", "time.dt_max=5e-4"]  # as StandingWave.HalfSpacingMeetsTheTargets
SLIDE_ON_BLOCK = ["bodies[1].velocity=[0.5, 0.0]", "dem.contacts[1].friction=0.0", "time.end=0.15"]  # as the C++ test


MIN_ORDER = 0.5  # below it the differences barely shrink: no extrapolation or GCI is quoted


def fmt_order(r):
    """The observed order of a richardson() result, or why there is none."""
    return f"{r['order']:.2f}" if np.isfinite(r["order"]) else "none (not converging monotonically)"


class Run:
    """One mpsdem run: case file, --set overrides, run folder."""

    def __init__(self, key, case, sets, out_root):  # out_root: validation/runs (not committed)
        self.key, self.case, self.sets = key, case, list(sets)
        self.dir = os.path.join(out_root, key)
        self.ok, self.wall, self.log = False, 0.0, ""

    def command(self, mpsdem):
        cmd = [mpsdem, "run", os.path.join("cases", self.case), "--out", os.path.relpath(self.dir, ROOT), "--overwrite", "-q",
               "--threads", "1"]
        for s in self.sets:
            cmd += ["--set", s]
        return cmd

    def execute(self, mpsdem):
        t0 = time.time()
        p = subprocess.run(self.command(mpsdem), cwd=ROOT, capture_output=True, text=True)
        self.wall, self.ok, self.log = time.time() - t0, p.returncode == 0, p.stdout + p.stderr
        return self

    def csv(self, rel):
        return read_csv(os.path.join(self.dir, rel))

    def info(self):
        """run.json, or {} for a run that was stopped before writing it."""
        path = os.path.join(self.dir, "run.json")
        if not os.path.isfile(path):
            return {}
        with open(path) as f:
            return json.load(f)


def ref(case, name):
    return read_csv(os.path.join(ROOT, "cases", case, "reference", name))


def tolerance(case, key):
    """The target of [key] in cases/<case>/reference/tolerances.toml (the C++ tests read the same file)."""
    import tomllib
    with open(os.path.join(ROOT, "cases", case, "reference", "tolerances.toml"), "rb") as f:
        return float(tomllib.load(f)[key]["target"])


def pct(x):
    """A tolerance as a percentage for the report's target column."""
    return f"{100 * x:g} %"


def figure(path, draw, size=(6, 4)):
    fig, ax = plt.subplots(figsize=size)
    draw(ax)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return os.path.basename(path)


def label_axes(ax, xlabel, ylabel, xlim=None, ylim=None):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if xlim:
        ax.set_xlim(*xlim)
    if ylim:
        ax.set_ylim(*ylim)


class Section:
    """One case of the report; run is the run it reproduces (others: more runs of a study)."""

    def __init__(self, title, run, setup, others=()):
        self.title, self.run, self.setup, self.others = title, run, setup, list(others)
        self.rows, self.figures, self.notes = [], [], []

    def check(self, quantity, value, target, passed):
        """passed: True / False, or None for a reported number without a tolerance."""
        self.rows.append((quantity, value, target, {True: "pass", False: "**fail**", None: "reported"}[passed]))
        return passed

    def markdown(self, mpsdem):
        out = [f"## {self.title}", "", self.setup, ""]
        for f in self.figures:
            out.append(f"![{f}]({f})")
        out += ["", "| quantity | measured | target | result |", "|---|---|---|---|"]
        out += [f"| {q} | {v} | {t} | {r} |" for q, v, t, r in self.rows]
        out += [""] + self.notes
        for run in [self.run] + self.others:
            cmd = " ".join(shlex.quote(c) for c in run.command("build/mpsdem"))
            info = run.info() if run.ok else {}
            if run.ok and (not info or info.get("status") == "interrupted"):
                out.append("This run was stopped before its end: the numbers cover the time it reached"
                           + (f" (t = {info['simulated_time_s']:.3f} s)." if info else "."))
            particles = info.get("particles", {})
            conserved = particles.get("fluid") == particles.get("fluid_at_end")
            guard = particles.get("wall_corrections")
            threads = info.get("threads", 1)  # as the run was made (a reproduce command gives 1)
            out += ["", f"Wall time {run.wall:.0f} s ({threads} thread{'s' if threads != 1 else ''}). Particles {particles.get('total', '?')}; fluid "
                    f"{particles.get('fluid', '?')} at the start, {particles.get('fluid_at_end', '?')} at the end "
                    f"(mass {'conserved' if conserved else '**not conserved**'})"
                    + (f"; fluid particles put back out of a wall by the wall guard: {guard}." if guard is not None else "."),
                    "", f"Reproduce: `{cmd}`", ""]
        return "\n".join(out)

    def passed(self):
        return all(r != "**fail**" for _, _, _, r in self.rows)

    def builds(self):
        """The program versions (git describe) that ran this section's runs."""
        return sorted({r.info().get("program", {}).get("git", "?") for r in [self.run] + self.others if r.ok})


def hydrostatic(run, out, dim, width, depth, l0):
    """Still water: floor pressure, layer-averaged profile and noise over the last quarter of the
    run (from the frames, every 0.01 s; the C++ test samples every step), leaks, false surface flags."""
    rho, g = 1000.0, 9.81
    up = dim - 1
    s = Section(f"Hydrostatic {'tank' if dim == 2 else 'box'}, {dim}D (`cases/hydrostatic_{dim}d`)", run,
                f"{depth} m of still water, {width} m wide, l0 = {l0} m. Reference `rho g (H - y)`; the floor's wall "
                "particles sit l0/2 below the floor, where `rho g (H + l0/2)` is due. Averages over the last quarter "
                "of the run, from the frames." + (
                    " The case sets `surface_pressure = \"hydrostatic\"` and `expansion_weight = 0.1` "
                    "(docs/case-format.md, \"Choosing the fluid numerics\")." if dim == 3 else ""))
    frames = series_files(os.path.join(run.dir, "series.pvd"))
    t_end = frames[-1][0]
    floor, layers, leaked, false_surface = [], {}, 0, 0
    for t, path in frames:
        f = read_vtp(path)
        x, kind, p = f["points"], f["kind"], f["pressure"]
        fl = kind == KIND_FLUID
        xf = x[fl]
        leaked += int(((xf[:, :up] <= 0) | (xf[:, :up] >= width)).any(axis=1).sum() + (xf[:, up] <= 0).sum())
        false_surface += int((f["free_surface"][fl].astype(bool) & (xf[:, up] < depth - 3 * l0)).sum())
        if t < 0.75 * t_end - 1e-9:
            continue
        middle = np.all((x[:, :up] > 0.3 * width) & (x[:, :up] < 0.7 * width), axis=1)
        on_floor = (kind == KIND_WALL) & (np.abs(x[:, up] + 0.5 * l0) < 1e-9) & middle
        floor.append(p[on_floor].mean())
        for z, pz in zip(xf[:, up], p[fl]):  # layer k at (k + 1/2) l0: floor() bins it whole
            layers.setdefault(int(np.floor(z / l0)), []).append((z, pz))
    floor = np.array(floor) / (rho * g * (depth + 0.5 * l0))
    z = np.array([np.mean([a for a, _ in v]) for _, v in sorted(layers.items())])
    pz = np.array([np.mean([b for _, b in v]) for _, v in sorted(layers.items())])
    exact = rho * g * (depth - z)
    profile = float(np.sqrt(np.sum((pz - exact) ** 2) / np.sum(exact ** 2)))
    case = f"hydrostatic_{dim}d"
    tf, tp = tolerance(case, "floor_pressure"), tolerance(case, "profile")
    s.check("floor wall pressure / rho g (H + l0/2)", f"{floor.mean():.4f}", f"1 +- {tf:g}", abs(floor.mean() - 1) <= tf)
    s.check("layer-averaged pressure profile, relative L2", f"{100 * profile:.2f} %", f"< {pct(tp)}", profile < tp)
    s.check("floor pressure noise, std / rho g H", f"{100 * floor.std():.2f} %", "", None)
    s.check(f"fluid particles outside the tank / flagged free surface below the top two layers (in {len(frames)} "
            "frames)", f"{leaked} / {false_surface}", "0 / 0", leaked == 0 and false_surface == 0)
    force_csv = os.path.join(run.dir, "probes", "left_wall_force.csv")
    if os.path.isfile(force_csv):  # the case's wall-force probe on the wall at x = 0 (2D)
        f = read_csv(force_csv)
        late = f["time"] >= 0.75 * f["time"][-1] - 1e-9
        ratio = -f["fx_N_per_m"][late].mean() / (0.5 * rho * g * depth ** 2)
        tw = tolerance(case, "side_wall_force")
        s.check("`wall_force` probe on the wall at x = 0 / (rho g H^2 / 2)", f"{ratio:.4f}", f"1 +- {tw:g}",
                abs(ratio - 1) <= tw)

    def draw(ax):
        ax.plot(pz / (rho * g * depth), z / depth, "o", ms=3, label="mpsdem, layer means")
        ax.plot(1 - np.linspace(0, 1, 11), np.linspace(0, 1, 11), "k-", label="rho g (H - y)")
        ax.set_xlabel("p / rho g H")
        ax.set_ylabel("y / H")
    s.figures.append(figure(os.path.join(out, f"hydrostatic_{dim}d_profile.png"), draw, size=(4.5, 4)))
    return s


def water_level(frame, x0, half, l0):
    """Top of the water (highest fluid particle + l0/2) in the strip |x - x0| < half."""
    x = frame["points"][frame["kind"] == KIND_FLUID]
    return x[np.abs(x[:, 0] - x0) < half, 1].max() + 0.5 * l0


def flotation(run, out, l0, h=0.1):
    s = Section("Floating block, density 500 (`cases/floating_block`)", run,
                f"A {h} m square block of density 500 released 2 cm above its equilibrium; the submerged depth "
                "(water level away from the block minus the block's bottom) averaged over t >= 1 s. Target: half "
                "the height within one l0.")
    b = run.csv("bodies/block.csv")
    drafts = []
    for t, path in series_files(os.path.join(run.dir, "series.pvd")):
        if t < 1.0:
            continue
        f = read_vtp(path)
        level = 0.5 * (water_level(f, 0.12, 0.05, l0) + water_level(f, 0.48, 0.05, l0))
        drafts.append(level - (np.interp(t, b["time"], b["y_m"]) - 0.5 * h))
    draft = float(np.mean(drafts))
    tol = tolerance("floating_block", "draft") * l0
    s.check("submerged depth", f"{draft:.4f} m ({(draft - 0.5 * h) / l0:+.2f} l0 from half)", f"{0.5 * h} m +- {tol:g}",
            abs(draft - 0.5 * h) <= tol)

    def draw(ax):
        ax.plot(b["time"], b["y_m"], "k-", label="centre of mass")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("y [m]")
    s.figures.append(figure(os.path.join(out, "floating_block_500.png"), draw))
    return s


def bodies_3d(dry, collisions, floating, out):
    """3D bodies, as the C++ tests: dry: (file, mu, run) on the 45 degree plane; collisions: (e, run)
    of two cubes head on; floating: the density-500 cube (cases/floating_block/box_3d.toml)."""
    s = Section("Bodies in 3D (`box_3d.toml`, `wedge_3d.toml` of sliding_block_dry, body_contact, floating_block)",
                floating, "Six degrees of freedom, DEM panels with two tangent axes, extruded walls and prisms: a box "
                "turned onto a dry 45 degree plane and Heinrich's wedge as a prism (drop at 0.3 s against Coulomb), "
                "two cubes colliding head on (sphere against sphere, no gravity), a cube of density 500 floating "
                "(heave only; draft over the last 0.4 s).", others=[r for _, _, r in dry] + [r for _, r in collisions])
    a = ref("sliding_block_dry", "analytic_block_on_45deg_incline_coulomb.csv")
    tol = tolerance("sliding_block_dry", "drop")
    for file, mu, run in dry:
        name = "wedge" if "wedge" in file else "block"
        b = run.csv(f"bodies/{name}.csv")
        got = np.interp(0.3, b["time"], b["z_m"][0] - b["z_m"])
        exact = np.interp(0.3, a["t"], a[f"vdrop_dry_mu{mu}"])
        s.check(f"{file}, drop at 0.3 s, mu = {mu}", f"{got:.5f} m (exact {exact:.5f}, {100 * (got - exact) / exact:+.3f} %)",
                f"within {pct(tol)}", abs(got - exact) < tol * exact)
    tol_e = tolerance("body_contact", "restitution")
    for e, run in collisions:
        v1, v2 = run.csv("bodies/striker.csv")["vx_m_s"][-1], run.csv("bodies/target.csv")["vx_m_s"][-1]
        s.check(f"cubes head on, e = {e}: (v2' - v1') / v0", f"{v2 - v1:.4f} ({100 * (v2 - v1 - e) / e:+.2f} %)",
                f"{e} within {pct(tol_e)}", abs(v2 - v1 - e) < tol_e * e)
    import tomllib
    with open(os.path.join(floating.dir, "case.toml"), "rb") as f:
        case = tomllib.load(f)
    l0, h = case["numerics"]["spacing"], 0.1
    lo, hi = case["walls"][0]["min"], case["walls"][0]["max"]
    b = floating.csv("bodies/block.csv")
    frames = series_files(os.path.join(floating.dir, "series.pvd"))
    end = frames[-1][0]
    drafts = []
    for t, path in frames:
        if t < end - 0.4 - 1e-9:
            continue
        f = read_vtp(path)
        x = f["points"][f["kind"] == KIND_FLUID]
        corner = (((x[:, 0] < lo[0] + 5 * l0) | (x[:, 0] > hi[0] - 5 * l0)) &
                  ((x[:, 1] < lo[1] + 5 * l0) | (x[:, 1] > hi[1] - 5 * l0)))
        drafts.append(x[corner, 2].max() + 0.5 * l0 - (np.interp(t, b["time"], b["z_m"]) - 0.5 * h))
    draft = float(np.mean(drafts))
    tol_d = tolerance("floating_block", "draft") * l0
    s.check("floating cube, submerged depth", f"{draft:.4f} m ({(draft - 0.5 * h) / l0:+.2f} l0 from half)",
            f"{0.5 * h} m +- {tol_d:g}", abs(draft - 0.5 * h) <= tol_d)

    def draw(ax):
        ax.plot(b["time"], b["z_m"], "k-", label="floating cube: centre of mass")
        label_axes(ax, "t [s]", "z [m]")
    s.figures.append(figure(os.path.join(out, "floating_cube_3d.png"), draw))
    return s


def block_on_floor(run, out):
    weight = (2000.0 - 1000.0) * 9.81 * 0.1 * 0.05
    s = Section("Block resting on the floor under water (`cases/block_on_floor`)", run,
                "A 0.1 m x 0.05 m block of density 2000 on the floor under 0.2 m of still water (NUMERICS trap 1): "
                f"its mean contact force over {BLOCK_ON_FLOOR_WINDOW[0]:g} s <= t <= {BLOCK_ON_FLOOR_WINDOW[1]:g} s "
                f"(settled) against its submerged weight {weight:.2f} N/m.")
    b = run.csv("bodies/block.csv")
    m = (b["time"] >= BLOCK_ON_FLOOR_WINDOW[0]) & (b["time"] <= BLOCK_ON_FLOOR_WINDOW[1])
    force = float(b["Fy_contact_normal_N"][m].mean())
    err = (force - weight) / weight
    tol = tolerance("block_on_floor", "contact_force")
    s.check("mean contact force / submerged weight - 1", f"{100 * err:+.1f} % ({force:.2f} N/m)", f"within {pct(tol)}",
            abs(err) <= tol)

    def draw(ax):
        ax.plot(b["time"], b["Fy_contact_normal_N"], "k-", lw=0.5, label="contact, normal (y)")
        ax.axhline(weight, color="r", ls="--", label="(rho_s - rho_w) g V")
        ax.set_ylim(0, 3 * weight)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("force [N/m]")
    s.figures.append(figure(os.path.join(out, "block_on_floor_force.png"), draw))
    return s


def qiu(run, out):
    l0 = 0.002
    s = Section("Rising block, Qiu et al. 2017 (`cases/floating_block/qiu2017.toml`)", run,
                "A block of density 800.5 released on the floor of a 0.052 m deep tank rises, overshoots and settles. "
                "Target: the mean centre height for t > 1.2 s within one l0 of the reference's 0.0448 m (which keeps "
                "the water level at 0.052 m; with the water volume conserved the level drops as the block surfaces, "
                "and the equilibrium is 0.0432 m). The case sets `expansion_weight = 0.1` and "
                "`surface_pressure = \"hydrostatic\"` (docs/case-format.md, \"Choosing the fluid numerics\").")
    b = run.csv("bodies/block.csv")
    r = ref("floating_block", "qiu2017_floating_block_rising_ycm.csv")
    mean = float(b["y_m"][b["time"] > 1.2].mean())
    top, t_top = peak(b["time"], b["y_m"])
    tol = tolerance("floating_block", "qiu_equilibrium") * l0
    s.check("equilibrium centre height (mean, t > 1.2 s)", f"{mean:.4f} m ({(mean - 0.0448) / l0:+.2f} l0)",
            f"0.0448 m +- {tol:g}", abs(mean - 0.0448) <= tol)
    sim_max, ref_max = local_maxima(b["time"], b["y_m"], 0.1), local_maxima(r["t"], r["y_cm"], 0.1)

    def first(m):
        return f"{m[0][1]:.4f} m at {m[0][0]:.2f} s" if m else "none"
    s.check("first overshoot: first maximum of the centre height, time", first(sim_max),
            f"digitised: {first(ref_max)}", None)
    s.check("period between maxima", f"{mean_period(sim_max):.3f} s ({len(sim_max)} maxima)",
            f"digitised: {mean_period(ref_max):.3f} s ({len(ref_max)} maxima)", None)
    s.check("highest centre height, time", f"{top:.4f} m at {t_top:.2f} s", "", None)
    e = curve_errors(b["time"], b["y_m"], r["t"], r["y_cm"], relative=False)
    s.check("RMS difference from the digitised curve", f"{1000 * e['rms']:.2f} mm", "", None)

    def draw(ax):
        ax.plot(b["time"], b["y_m"], "k-", label="mpsdem")
        ax.plot(r["t"], r["y_cm"], "o", ms=3, label="Qiu et al. 2017, digitised")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("centre height [m]")
    s.figures.append(figure(os.path.join(out, "qiu2017_rising_block.png"), draw))
    return s


def dam_break(run, out):
    L, g, l0 = 0.146, 9.81, 0.0073
    s = Section("Dam break, Martin & Moyce / Koshizuka & Oka (`cases/dam_break_2d`)", run,
                f"Column L = {L} m wide, 2L high; l0 = L/20; front = largest fluid x (the test's definition: the "
                f"probe's value minus l0/2). Target: within {pct(tolerance('dam_break_2d', 'front_martin_moyce'))} of "
                "Martin & Moyce for T <= 3.")
    f = run.csv("probes/front.csv")
    T, Z = f["time"] * np.sqrt(2 * g / L), (f["front_m"] - 0.5 * l0) / L
    mm = ref("dam_break_2d", "martin_moyce_1952_surge_front_a225in_n2eq2.csv")
    ko = ref("dam_break_2d", "koshizuka_oka_1996_surge_front_experiment.csv")
    # (the experiments' own column widths, to put a delay in T into seconds)
    for name, r, key, width in (("Martin & Moyce", mm, "front_martin_moyce", 0.05715),
                                ("Koshizuka & Oka", ko, "front_koshizuka_oka", 0.146)):
        e = curve_errors(T, Z, r["T"], r["value"], window=(1e-9, 3.0))
        target = tolerance("dam_break_2d", key)
        s.check(f"front vs {name}: max relative error (T <= 3)", f"{100 * e['max']:.1f} % at T = {e['t_max']:.2f}",
                f"< {pct(target)}", e["max"] < target)
        s.check(f"front vs {name}: RMS relative error", f"{100 * e['rms']:.1f} %", "", None)
        # The experiments' release (a gate or diaphragm taking time to clear) is not modelled: how
        # much of the error a later start explains, shown and not judged.
        d, es = best_time_shift(T, Z, r["T"], r["value"], window=(1e-9, 3.0), shifts=np.arange(0.0, 0.601, 0.01))
        s.check(f"front vs {name}: the same with the simulation started later by the best delay",
                f"{100 * es['max']:.1f} % at T = {es['t_max']:.2f}, delay {d:.2f} ({d / np.sqrt(2 * g / width) * 1e3:.1f} ms "
                f"in the experiment)",
                "(not judged)", None)

    def draw(ax):
        ax.plot(T, Z, "k-", label="mpsdem, l0 = L/20")
        ax.plot(mm["T"], mm["value"], "o", label="Martin & Moyce 1952")
        ax.plot(ko["T"], ko["value"], "s", mfc="none", label="Koshizuka & Oka 1996")
        ax.set_xlim(0, 3.2)
        ax.set_xlabel("T = t sqrt(2g/L)")
        ax.set_ylabel("Z = front / L")
    s.figures.append(figure(os.path.join(out, "dam_break_front.png"), draw))
    return s


def lobovsky(run, out):
    H, g, rho = 0.3, 9.81, 1000.0
    s = Section("Dam break on a wall, Lobovsky et al. 2014 (`cases/dam_break_lobovsky_2d`)", run,
                "H = 0.3 m, l0 = 0.01 m (coarse); sensor 1, 3 mm above the floor on the downstream wall. "
                "Target: first impact (p > 0.5 rho g H) within 10 % of the measured time.")
    p = run.csv("probes/sensor1.csv")
    T, P = p["time"] * np.sqrt(g / H), p[[k for k in p if k != "time"][0]] / (rho * g * H)
    r = ref("dam_break_lobovsky_2d", "lobovsky_2014_H300_sensor1_z3mm.csv")
    ts, tr = first_crossing(T, P, 0.5, interpolate=False), first_crossing(r["T"], r["value"], 0.5, interpolate=False)
    tol = tolerance("dam_break_lobovsky_2d", "impact_arrival")
    s.check("impact arrival T", f"{ts:.3f} (measured {tr:.3f}, {100 * (ts - tr) / tr:+.1f} %)", f"within {pct(tol)}",
            abs(ts - tr) < tol * tr)
    pk, tpk = peak(T, P)
    s.check("peak p / rho g H", f"{pk:.2f} at T = {tpk:.2f} (measured {r['value'].max():.2f})", "", None)

    def draw(ax):
        ax.plot(T, P, "k-", lw=0.8, label="mpsdem, l0 = 0.01 m")
        ax.plot(r["T"], r["value"], "o", ms=3, label="Lobovsky et al. 2014")
        ax.set_xlabel("T = t sqrt(g/H)")
        ax.set_ylabel("p / rho g H")
    s.figures.append(figure(os.path.join(out, "lobovsky_sensor1.png"), draw))
    return s


def dry_incline(runs, out):
    r0 = runs[0]
    s = Section("Block on a dry 45 degree plane (`cases/sliding_block_dry`)", r0,
                "Coulomb friction mu = 0.27 and 0.36 against the exact solution; target: vertical drop at "
                "t = 0.3 s within 1 %.")
    a = ref("sliding_block_dry", "analytic_block_on_45deg_incline_coulomb.csv")

    def draw(ax):
        for run, mu in zip(runs, (0.27, 0.36)):
            b = run.csv("bodies/block.csv")
            drop = b["y_m"][0] - b["y_m"]
            exact = np.interp(0.3, a["t"], a[f"vdrop_dry_mu{mu}"])
            got = np.interp(0.3, b["time"], drop)
            tol = tolerance("sliding_block_dry", "drop")
            s.check(f"drop at 0.3 s, mu = {mu}", f"{got:.5f} m (exact {exact:.5f}, {100 * (got - exact) / exact:+.3f} %)",
                    f"within {pct(tol)}", abs(got - exact) < tol * exact)
            ax.plot(b["time"], drop, "-", label=f"mpsdem, mu = {mu}")
            ax.plot(a["t"], a[f"vdrop_dry_mu{mu}"], "k:", label=f"exact, mu = {mu}")
        label_axes(ax, "t [s]", "vertical drop [m]", (0, 0.35), (0, 0.25))
    s.figures.append(figure(os.path.join(out, "dry_incline.png"), draw))
    return s


def restitution(runs, out):
    s = Section("Restitution of a dropped block (`cases/restitution`)", runs[0],
                "Rebound over approach speed against the set coefficient; target within 3 %.")
    for run, e in zip(runs, (0.2, 0.5, 0.9)):
        b = run.csv("bodies/block.csv")
        c = b["contacts"] > 0
        first = np.nonzero(c)[0][0]
        after = first + np.nonzero(~c[first:])[0][0]
        ratio = b["vy_m_s"][after] / -b["vy_m_s"][first - 1]
        tol = tolerance("restitution", "restitution")
        s.check(f"e = {e}", f"{ratio:.4f}", f"within {pct(tol)}", abs(ratio - e) < tol * e)
    return s


def body_mass(path):
    """The mass a bodies/<name>.csv names in its first comment line [kg, per metre in 2D]."""
    return float(re.search(r"mass ([0-9.eE+-]+) kg", comments(path)[0]).group(1))


def body_contact(collisions, stack, slide, out):
    """collisions: (e, mass ratio, run) of the head-on impacts; stack: the blocks stacked at rest;
    slide: the upper block launched along the lower one (SLIDE_ON_BLOCK)."""
    s = Section("Contact between two bodies (`cases/body_contact`)", collisions[0][2],
                "A block at 1 m/s hitting a block at rest, no gravity: the velocities after the impact "
                "against the analytic one-dimensional collision with the set e (targets: e within 3 %, each "
                "velocity within 0.01 v0, momentum unchanged to 1e-9); two blocks stacked on the floor at "
                "rest (`stack.toml`: speeds under 1e-4 m/s, each carrying what lies on it within 0.1 %); the "
                "upper block launched at 0.5 m/s along the lower one on a frictionless floor (Coulomb: each "
                "velocity within 1 % of the upper block's speed change).",
                others=[r for _, _, r in collisions[1:]] + [stack, slide])
    a = ref("body_contact", "analytic_head_on_collision.csv")
    for e, ratio, run in collisions:
        k = int(np.nonzero((a["e"] == e) & (a["mass_ratio"] == ratio))[0][0])
        striker, target = run.csv("bodies/striker.csv"), run.csv("bodies/target.csv")
        v1, v2 = striker["vx_m_s"][-1], target["vx_m_s"][-1]
        m1, m2 = (body_mass(os.path.join(run.dir, "bodies", f"{n}.csv")) for n in ("striker", "target"))
        p0, p1 = m1 * striker["vx_m_s"][0], m1 * v1 + m2 * v2
        e_meas = v2 - v1
        tol_e, tol_v = tolerance("body_contact", "restitution"), tolerance("body_contact", "velocity")
        s.check(f"e = {e}, m2/m1 = {ratio:g}: measured e", f"{e_meas:.4f} ({100 * (e_meas - e) / e:+.2f} %)",
                f"within {pct(tol_e)}", abs(e_meas - e) < tol_e * e)
        s.check(f"e = {e}, m2/m1 = {ratio:g}: velocities after", f"{v1:+.4f} / {v2:.4f} m/s (exact "
                f"{a['striker_after_over_v0'][k]:+.4f} / {a['target_after_over_v0'][k]:.4f})", f"within {tol_v:g} v0",
                max(abs(v1 - a["striker_after_over_v0"][k]), abs(v2 - a["target_after_over_v0"][k])) < tol_v)
        s.check(f"e = {e}, m2/m1 = {ratio:g}: momentum change", f"{abs(p1 - p0) / p0:.1e}",
                f"below {tolerance('body_contact', 'momentum'):g}", abs(p1 - p0) / p0 < tolerance("body_contact", "momentum"))
    lower, upper = stack.csv("bodies/lower.csv"), stack.csv("bodies/upper.csv")
    speed = max(np.hypot(b["vx_m_s"][-1], b["vy_m_s"][-1]) for b in (lower, upper))
    s.check("stack: largest speed at the end", f"{speed:.2e} m/s", f"below {tolerance('body_contact', 'rest_speed'):g} m/s",
            speed < tolerance("body_contact", "rest_speed"))
    tol_w = tolerance("body_contact", "carried_weight")
    for name, b in (("upper", upper), ("lower", lower)):
        f = b["Fy_contact_normal_N"][-1]
        weight = -b["Fy_gravity_N"][-1]
        s.check(f"stack: contact force on the {name} block / its weight", f"{f / weight:.5f}", f"1 +- {tol_w:g}",
                abs(f / weight - 1.0) < tol_w)

    lo, up = slide.csv("bodies/lower.csv"), slide.csv("bodies/upper.csv")
    import tomllib
    with open(os.path.join(slide.dir, "case.toml"), "rb") as f:
        case = tomllib.load(f)  # the run's copy, with the --set values applied
    mu, g = case["dem"]["contacts"][0]["friction"], -case["physics"]["gravity"][1]
    v0, t_check = case["bodies"][1]["velocity"][0], 0.04
    m_l, m_u = (body_mass(os.path.join(slide.dir, "bodies", f"{n}.csv")) for n in ("lower", "upper"))
    exact_u, exact_l = v0 - mu * g * t_check, mu * g * m_u / m_l * t_check
    got_u, got_l = np.interp(t_check, up["time"], up["vx_m_s"]), np.interp(t_check, lo["time"], lo["vx_m_s"])
    tol_c = tolerance("body_contact", "coulomb") * (v0 - exact_u)
    s.check(f"sliding block: velocities at t = {t_check} s, upper / lower",
            f"{got_u:.5f} / {got_l:.5f} m/s (Coulomb {exact_u:.5f} / {exact_l:.5f})", f"within {tol_c:.1e} m/s",
            max(abs(got_u - exact_u), abs(got_l - exact_l)) < tol_c)
    common = v0 * m_u / (m_u + m_l)
    s.check("sliding block: velocities at the end", f"{up['vx_m_s'][-1]:.5f} / {lo['vx_m_s'][-1]:.5f} m/s "
            f"(common {common:.5f})", f"within {tol_c:.1e} m/s",
            max(abs(up["vx_m_s"][-1] - common), abs(lo["vx_m_s"][-1] - common)) < tol_c)

    def draw(ax):
        for e, ratio, run in collisions:
            if e != 0.5:
                continue
            k = int(np.nonzero((a["e"] == e) & (a["mass_ratio"] == ratio))[0][0])
            for name, style in (("striker", "-"), ("target", "--")):
                b = run.csv(f"bodies/{name}.csv")
                ax.plot(b["time"], b["vx_m_s"], style, label=f"{name}, e = {e}, m2/m1 = {ratio:g}")
                ax.axhline(a[f"{name}_after_over_v0"][k], color="k", ls=":", lw=0.8)
        label_axes(ax, "t [s]", "velocity along x [m/s]")
    s.figures.append(figure(os.path.join(out, "body_contact_collision.png"), draw))
    return s


def lowest_corner(run_dir, body, index=0):
    """Height of the body's lowest corner in time: the polygon of the run's case.toml moved by the
    body's pose (centre of mass and angle)."""
    poly, com = body_polygon(run_dir, index)
    rel = poly - com
    th = body["angle_rad"]
    ys_world = body["y_m"][:, None] + np.sin(th)[:, None] * rel[None, :, 0] + np.cos(th)[:, None] * rel[None, :, 1]
    return ys_world.min(axis=1)


def leaks(run_dir, body, l0, index=0):
    """Fluid particles more than l0/2 behind the ramp (x + y = 1 for x < 1) or the floor, and
    inside the wedge (body number index, its rows `body`) at its pose, summed over every frame:
    (behind, inside, frames)."""
    from matplotlib.path import Path
    poly, com = body_polygon(run_dir, index)
    behind = inside = frames = 0
    for t, path in series_files(os.path.join(run_dir, "series.pvd")):
        f = read_vtp(path)
        x = f["points"][f["kind"] == KIND_FLUID][:, :2]
        depth = np.where(x[:, 0] < 1.0, (1.0 - x[:, 0] - x[:, 1]) / np.sqrt(2.0), -x[:, 1])
        behind += int((depth > 0.5 * l0).sum())
        k = int(np.argmin(np.abs(body["time"] - t)))
        th = body["angle_rad"][k]
        rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        wedge = (rot @ (poly - com).T).T + [body["x_m"][k], body["y_m"][k]]
        # inside the outline and farther than l0/2 from it
        inner = Path(wedge).contains_points(x)
        if inner.any():
            d = np.full(inner.sum(), np.inf)
            for a_, b_ in zip(wedge, np.roll(wedge, -1, axis=0)):
                ab = b_ - a_
                p = x[inner] - a_
                u = np.clip(p @ ab / (ab @ ab), 0, 1)
                d = np.minimum(d, np.linalg.norm(p - np.outer(u, ab), axis=1))
            inside += int((d > 0.5 * l0).sum())
        frames += 1
    return behind, inside, frames


def body_polygon(run_dir, index=0):
    """A body's polygon in the run's case.toml (the first body's by default) and its centroid."""
    import tomllib
    with open(os.path.join(run_dir, "case.toml"), "rb") as f:
        poly = np.array(tomllib.load(f)["bodies"][index]["polygon"], float)
    x, y = poly[:, 0], poly[:, 1]
    xs, ys = np.roll(x, -1), np.roll(y, -1)
    c = x * ys - xs * y
    area = c.sum() / 2
    return poly, np.array([((x + xs) * c).sum(), ((y + ys) * c).sum()]) / (6 * area)


def two_slides(run, out, l0):
    """Two wedges on the Heinrich ramp (cases/two_slides), as TwoSlides.RearCatchesTheFrontWithoutPassingIntoIt."""
    s = Section(f"Two slides on one ramp, l0 = {l0} m (`cases/two_slides`)", run,
                "Two wedges 0.24 m x 0.24 m, density 2000, under 1 m of water on the Heinrich ramp: the rear one "
                "(mu = 0.27) catches the front one (mu = 0.5) and pushes it. No measured data: checked are the "
                "contact between them on the ramp (before the front one lands), the overlaps (< 0.1 l0, with the "
                "walls or with each other), no water inside either wedge or behind the ramp, the front wedge "
                "landed (lowest corner drop 0.24 m within one l0), and the wedges' kinetic energy never above the "
                "work of their submerged weights (water and contact only take energy away). The rear wedge stops on "
                "the slope against the front one, or climbs onto it and tumbles over it, knocking it into motion "
                "again (the front one still moving at 2.0 s in 3 of 5 runs differing only in dt_max, 2026-12-23): "
                "the final speeds are shown, not judged.")
    t_corner, t_overlap, t_energy = (tolerance("two_slides", k) for k in ("corner_drop", "overlap", "energy_excess"))
    rows = {name: run.csv(f"bodies/{name}.csv") for name in ("front", "rear")}
    info = run.info()
    props = {b["name"]: b for b in info["bodies"]}
    import tomllib
    rho = tomllib.loads(info["resolved_case"])["fluid"]["density"]
    kinetic = sum(0.5 * props[n]["mass_kg"] * (rows[n]["vx_m_s"] ** 2 + rows[n]["vy_m_s"] ** 2)
                  + 0.5 * props[n]["inertia_kg_m2"] * rows[n]["omega_rad_s"] ** 2 for n in rows)
    work = sum((props[n]["mass_kg"] - rho * props[n]["volume_m3"]) * 9.81 * (rows[n]["y_m"][0] - rows[n]["y_m"])
               for n in rows)
    excess = float(np.max(kinetic - work))
    s.check("kinetic energy less the submerged weights' work, at most (of the largest work)",
            f"{excess:.2f} J ({excess / work.max():+.3f})", f"<= {t_energy:g}", excess <= t_energy * work.max())
    t_release = release_time(run.dir)
    touching = rows["rear"]["body_contacts"] > 0
    first = rows["rear"]["time"][np.argmax(touching)] - t_release if touching.any() else float("nan")
    s.check("first contact between the wedges, after the release", f"{first:.3f} s" if touching.any() else "none",
            "before the front one lands (0.7 s)", bool(touching.any()) and first < 0.7)
    for index, name in enumerate(("front", "rear")):
        b = rows[name]
        overlap = b["max_overlap_m"].max()
        s.check(f"{name}: deepest DEM overlap", f"{overlap:.2e} m ({overlap / l0:.3f} l0)", f"< {t_overlap:g} l0",
                overlap < t_overlap * l0)
        behind, inside, frames = leaks(run.dir, b, l0, index)
        s.check(f"{name}: fluid behind the ramp / inside the wedge by more than l0/2 (in {frames} frames)",
                f"{behind} / {inside}", "0 / 0", behind == 0 and inside == 0)
        low = lowest_corner(run.dir, b, index)
        speed = np.hypot(b["vx_m_s"][-1], b["vy_m_s"][-1])
        if name == "front":
            s.check("front: drop of the lowest corner at the end", f"{low[0] - low[-1]:.4f} m",
                    f"0.24 m +- {t_corner * l0:g}", abs(low[0] - low[-1] - 0.24) <= t_corner * l0)
            s.check("front: final speed", f"{speed:.2e} m/s", "(not judged: see above)", None)
        else:
            s.check("rear: lowest corner at the end", f"y = {low[-1]:.3f} m", "", None)
            s.check("rear: final speed", f"{speed:.2e} m/s", "(not judged: see above)", None)

    def draw(ax):
        for name in ("front", "rear"):
            b = rows[name]
            ax.plot(b["time"] - t_release, b["y_m"][0] - b["y_m"], label=f"{name}: drop of the centre of mass")
        ax.axvline(first, color="k", ls=":", lw=0.8, label="first contact")
        label_axes(ax, "t after the release [s]", "drop [m]")
    s.figures.append(figure(os.path.join(out, "two_slides.png"), draw))
    return s


def gradient_note(run):
    """The sentence a section adds when its run used a moment-matrix gradient (run.json)."""
    mps = run.info().get("mps", {})
    correction = mps.get("gradient_correction", "none")
    if correction == "none":
        return ""
    walls = " and `wall_pairs = \"normal\"`" if mps.get("wall_pairs") == "normal" else ""
    return (f" The case sets `gradient_correction = \"{correction}\"`{walls} (docs/case-format.md, \"Choosing the "
            "fluid numerics\").")


def wavemaker(run, out, x_gauge=1.0, window=(3.0, 5.0), depth=0.3, g=9.81):
    """Piston wavemaker (cases/piston_wavemaker), as PistonWavemaker.PaddleFollowsItsLawAndMakesTheWavesOfLinearTheory:
    the first harmonic's height at the gauge (a least-squares fit over whole periods) against linear piston
    wavemaker theory; the crest to trough per period reported beside it."""
    import tomllib
    with open(os.path.join(run.dir, "case.toml"), "rb") as f:
        motion = tomllib.load(f)["bodies"][0]["motion"]
    period, stroke = motion["period"], 2.0 * motion["amplitude"]
    omega = 2 * np.pi / period
    k = omega ** 2 / g
    for _ in range(200):
        k = omega ** 2 / (g * np.tanh(k * depth))
    kh = k * depth
    expected = 2 * (np.cosh(2 * kh) - 1) / (np.sinh(2 * kh) + 2 * kh) * stroke
    s = Section("Piston wavemaker (`cases/piston_wavemaker`)", run,
                f"A paddle with a prescribed sine motion (stroke {stroke:g} m, period {period:g} s) in {depth} m of "
                f"water (kh = {kh:.3f}); the wave height at x = {x_gauge} m over {window[0]:g}-{window[1]:g} s against "
                "linear wavemaker theory for a piston, H / S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh) (Dean & Dalrymple "
                f"1991, sec. 6.3): H = {expected:.4f} m, against the first harmonic's height, a least-squares fit "
                "of a mean and three harmonics to the gauge's samples (the number-density gauge: docs/case-format.md, "
                "\"Which wave gauge\"). One run's first harmonic scatters by about 0.03 of the theory's (1 sd) between "
                "runs perturbed at round-off (13 runs 0.82-0.94; docs/validation.md, \"The gauge's noise and the first "
                "harmonic\")." + gradient_note(run))
    gauge = run.csv(f"probes/gauge_x{x_gauge:.1f}".replace(".", "p") + ".csv")
    t, eta = gauge["time"], gauge["elevation_m"]
    heights = []
    for a in np.arange(window[0], window[1] - 0.5 * period, period):
        m = (t >= a) & (t < a + period)
        heights.append(eta[m].max() - eta[m].min())
    m = (t >= window[0]) & (t < window[1])
    fit = harmonic_heights(t[m], eta[m], period)
    ratio = fit["heights"][0] / expected
    target = tolerance("piston_wavemaker", "wave_height")
    s.check(f"first harmonic's height at x = {x_gauge} m / theory", f"{ratio:.3f} ({fit['heights'][0]:.4f} m)",
            f"1 +- {target:g}", abs(ratio - 1) <= target)
    s.check("second and third harmonics / the first; residual of the fit",
            f"{fit['heights'][1] / fit['heights'][0]:.3f}, {fit['heights'][2] / fit['heights'][0]:.3f}; "
            f"{1e3 * fit['rms_residual']:.2f} mm", "", None)
    s.check("crest to trough per period / theory", f"{float(np.mean(heights)) / expected:.3f}", "", None)
    b = run.csv("bodies/piston.csv")
    t_b, ramp = b["time"], motion.get("ramp", 0.0)
    rise = np.clip(t_b / ramp, 0.0, 1.0) if ramp > 0 else np.ones_like(t_b)  # through the ramp: 0 -> 1
    law = np.where(t_b > 0, motion["amplitude"] * 0.5 * (1 - np.cos(np.pi * rise)) * np.sin(omega * t_b), 0.0)
    off = float(np.abs((b["x_m"] - b["x_m"][0]) - law).max())
    s.check("paddle against its law (largest difference)", f"{off:.1e} m", "< 1e-9 m (the CSV's digits)", off < 1e-9)

    def draw(ax):
        ax.plot(t, eta - depth, "k-", lw=0.8, label=f"mpsdem, x = {x_gauge} m")
        ax.plot(t[m], fit["fitted"] - depth, "C3--", lw=1.0, label="fit: three harmonics")
        ax.axhspan(-expected / 2, expected / 2, color="C0", alpha=0.15, label="linear theory: +-H/2")
        ax.axvspan(*window, color="0.9", zorder=0)
        label_axes(ax, "t [s]", "surface elevation [m]")
    s.figures.append(figure(os.path.join(out, "piston_wavemaker.png"), draw))
    return s


def standing_wave(run, out, suffix="", tank=0.68, depth=0.3, g=9.81):
    """Standing wave (cases/standing_wave), as StandingWave.PeriodAndDecayAgainstLinearTheory (and, at half
    the spacing or in 3D, StandingWave.HalfSpacingMeetsTheTargets / In3DMeetsTheTargets): the period and
    the decay per period of the surface's first mode against linear theory (from the frames). suffix: of
    the figure's name."""
    l0 = run.info()["mps"]["spacing_m"]
    dim = run.info()["case"]["dimension"]
    k = np.pi / tank
    theory = 2 * np.pi / np.sqrt(g * k * np.tanh(k * depth))
    columns = int(round(tank / l0))
    xc = (np.arange(columns) + 0.5) * l0
    t, mode = [], []
    for time_s, path in series_files(os.path.join(run.dir, "series.pvd")):
        f = read_vtp(path)
        fluid = f["kind"] == KIND_FLUID
        x, y = f["points"][fluid, 0], f["points"][fluid, dim - 1]  # columns span the 3D tank's width
        top = np.full(columns, -1e9)
        np.maximum.at(top, np.clip((x / l0).astype(int), 0, columns - 1), y)
        t.append(time_s)
        mode.append(2.0 / columns * np.sum((top - top.mean()) * np.cos(k * xc)))
    t, mode = np.array(t), np.array(mode)
    # Zero crossings with hysteresis, as the test: one counts when the mode next reaches the other
    # side's 10 % of its start (noise crosses zero many times as the mode passes through it); they
    # give the first guess of the period for the damped-cosine fit over the whole run.
    band, state, last = 0.1 * abs(mode[0]), 1 if mode[0] > 0 else -1, 0.0
    cross = []
    for i in range(1, len(t)):
        if (mode[i - 1] > 0) != (mode[i] > 0):
            last = t[i - 1] - mode[i - 1] * (t[i] - t[i - 1]) / (mode[i] - mode[i - 1])
        if state * mode[i] < -band:
            cross.append(last)
            state = -state
    fit = fit_damped_cosine(t, mode, 2 * (cross[-1] - cross[0]) / (len(cross) - 1))
    period, kept = fit["period"], fit["kept"]
    where = "`cases/standing_wave`" if dim == 2 else "3D, `cases/standing_wave/tank_3d.toml`"
    s = Section(f"Standing wave, l0 = {l0:g} m ({where})", run,
                f"The first sloshing mode of a {tank} m tank with {depth} m of water (kh = {k * depth:.3f}), released "
                f"from rest with eta = a cos(kx), a = 0.01 m; l0 = {l0:g} m. Linear theory (Lamb 1932, sec. 227): "
                f"T = 2 pi / sqrt(g k tanh kh) = {theory:.4f} s, no decay (viscous: 0.03 % per period). The "
                "surface's first mode from the frames (every 0.02 s, as the test samples it), a damped cosine "
                f"fitted to it from the release to the end (residual {fit['rms_residual'] * 1e3:.2f} mm)." + gradient_note(run))
    tol = tolerance("standing_wave", "period")
    s.check("period / theory", f"{period / theory:.3f} ({period:.4f} s)", f"1 +- {tol:g}", abs(period / theory - 1) <= tol)
    tol = tolerance("standing_wave", "decay_per_period")
    s.check("amplitude kept per period", f"{kept:.3f}", f"1 +- {tol:g}", abs(kept - 1) <= tol)

    def draw(ax):
        ax.plot(t, mode, "k-", lw=0.9, label="mpsdem: surface's first mode")
        ax.plot(t, mode[0] * np.cos(2 * np.pi * t / theory), "C0--", lw=0.9, label="linear theory")
        envelope = fit["offset"] + np.outer([1, -1], fit["amplitude"] * fit["kept"] ** (t / period))
        ax.plot(t, envelope[0], "C3:", lw=0.9, label="fitted envelope")
        ax.plot(t, envelope[1], "C3:", lw=0.9)
        label_axes(ax, "t [s]", "mode amplitude [m]")
    s.figures.append(figure(os.path.join(out, f"standing_wave{suffix}.png"), draw))
    return s


def step_comparison(fixed, cfl, out):
    """The slide curve with a CFL-limited fluid step against the paper's fixed 1e-4 s."""
    a, b = fixed.csv("bodies/wedge.csv"), cfl.csv("bodies/wedge.csv")
    ta, tb = a["time"] - release_time(fixed.dir), b["time"] - release_time(cfl.dir)
    t_end = min(ta[-1], tb[-1])
    t = np.linspace(0, t_end, 200)
    da = np.interp(t, ta, a["y_m"][0] - a["y_m"])
    db = np.interp(t, tb, b["y_m"][0] - b["y_m"])
    diff = np.abs(db - da).max() / da.max()
    s = Section("Heinrich submarine, l0 = 0.01 m: CFL-limited step against the fixed step", cfl,
                f"Slide curve (drop of the centre of mass) with CFL 0.2, dt <= 5e-4 s against the paper's "
                f"dt = 1e-4 s, compared for t <= {t_end:.2f} s after the release. Target (performance issue): within "
                f"{pct(tolerance('heinrich_submarine', 'step_independence'))}.")
    tol = tolerance("heinrich_submarine", "step_independence")
    s.check("largest difference / largest drop", f"{100 * diff:.2f} %", f"< {pct(tol)}", diff < tol)
    return s


def step_study(runs, out, neighbour):
    """The coarse submarine slide at several fluid steps: the drop of the centre of mass against time
    after the release, each compared with the smallest step's; neighbour (label, run): a step barely
    off the smallest, whose difference is reported as the comparison's scatter."""
    curves = []
    for label, r in runs + [neighbour]:
        b = r.csv("bodies/wedge.csv")
        curves.append((label, b["time"] - release_time(r.dir), b["y_m"][0] - b["y_m"]))
    t_end = min(c[1][-1] for c in curves)
    t = np.linspace(0, t_end, 200)
    scatter = curves.pop()
    ref_label, ref_t, ref_d = curves[-1]
    ref = np.interp(t, ref_t, ref_d)
    s = Section("Heinrich submarine, l0 = 0.02 m: the slide against the fluid time step", runs[-1][1],
                f"Fixed steps and the CFL step of the tests, `numerics.gamma_speed` = 100 m/s (the density term of "
                f"eq. 8 as stiff at every step), compared with the smallest step ({ref_label}) for t <= {t_end:.2f} s "
                "after the release. Target (performance issue): within "
                f"{pct(tolerance('heinrich_submarine', 'step_independence'))}.")
    for label, tt, d in curves[:-1]:
        diff = np.abs(np.interp(t, tt, d) - ref).max() / ref.max()
        tol = tolerance("heinrich_submarine", "step_independence")
        s.check(f"{label}: largest difference / largest drop", f"{100 * diff:.2f} %", f"< {pct(tol)}", diff < tol)
    diff = np.abs(np.interp(t, scatter[1], scatter[2]) - ref).max() / ref.max()
    s.check(f"{scatter[0]} (5 % off the smallest step: the comparison's scatter): largest difference / largest drop",
            f"{100 * diff:.2f} %", "-", None)
    s.others += [r for _, r in runs[:-1]] + [neighbour[1]]

    def draw(ax):
        for label, tt, d in curves:
            ax.plot(tt, d, label=label)
        ax.set_xlim(0, t_end)
        ax.set_xlabel("t after the release [s]")
        ax.set_ylabel("vertical drop of the centre of mass [m]")
    s.figures.append(figure(os.path.join(out, "heinrich_submarine_0.02_steps.png"), draw))
    return s


def slide_convergence(runs, out):
    """The submarine slide and its free surface at successively halved spacings: observed order,
    Richardson extrapolation and GCI (tools/mpsdem_metrics.richardson) for each three in a row,
    over the time all three reached (a finest run may have been stopped early)."""
    spacings = [h for h, _ in runs]
    curves = []
    for h, r in runs:
        b = r.csv("bodies/wedge.csv")
        curves.append((b["time"] - release_time(r.dir), b["y_m"][0] - b["y_m"]))
    label = " / ".join(f"{h:g}" for h in spacings)
    s = Section(f"Heinrich submarine slide: convergence in the spacing (l0 = {label} m)", runs[-1][1],
                f"The slide (drop of the centre of mass) and the free surface at l0 = {label} m, CFL 0.2 with the "
                "step at most l0 / 20 s, so that gamma (0.25 with `gamma_speed` = 100 m/s) and the CFL number are "
                "the same at every spacing. For each three spacings in a row, over the time all three reached: "
                "observed order p = log(e1 / e2) / log 2 from the RMS differences e1 (coarse - medium) and e2 "
                "(medium - fine), Richardson estimate fine + (fine - medium) / (2^p - 1), and Roache's grid "
                "convergence index GCI = 1.25 e2 / (2^p - 1) of the finest of the three (neither quoted for p < "
                f"{MIN_ORDER}). The free surface leaves out spray (n/n0 < 0.5). Reported numbers: no tolerance is "
                "set.", others=[r for _, r in runs[:-1]])
    for (h, _), (tt, _) in zip(runs, curves):
        s.check(f"l0 = {h:g} m: simulated to", f"{tt[-1]:.2f} s after the release", "", None)
    extrapolated = []
    for k in range(len(runs) - 2):
        trio = curves[k:k + 3]
        name = "l0 = " + " / ".join(f"{h:g}" for h in spacings[k:k + 3]) + " m"
        t_end = min(tt[-1] for tt, _ in trio)
        if t_end < 0.1:
            continue  # the finest run had not got far enough
        t = np.linspace(0.0, t_end, 201)
        drops = [np.interp(t, tt, d) for tt, d in trio]
        whole = richardson(*drops)
        s.check(f"{name}, t <= {t_end:.2f} s: slide curve RMS differences e1 / e2",
                f"{1000 * whole['e_coarse_medium']:.1f} / {1000 * whole['e_medium_fine']:.1f} mm", "", None)
        s.check(f"{name}: slide curve, observed order", fmt_order(whole), "", None)
        if np.isfinite(whole["order"]) and whole["order"] >= MIN_ORDER:
            s.check(f"{name}: slide curve, GCI (RMS)", f"{1000 * whole['gci']:.1f} mm", "", None)
            extrapolated.append((name, t, whole))
        for instant in (0.25, 0.5, 0.75, 1.0):
            if instant > t_end + 1e-9:
                continue
            values = [float(np.interp(instant, t, d)) for d in drops]
            r = richardson(*values)
            extra = (f"; p = {r['order']:.2f}" + (f", extrapolated {r['extrapolated']:.4f} m, GCI {r['gci']:.4f} m"
                                                  if r["order"] >= MIN_ORDER else "")
                     if np.isfinite(r["order"]) else "; not monotone: no order")
            s.check(f"{name}: drop at t = {instant} s after the release",
                    " / ".join(f"{v:.4f}" for v in values) + " m" + extra, "", None)

    def draw(ax):
        for h, (tt, d) in zip(spacings, curves):
            ax.plot(tt, d, label=f"l0 = {h:g} m")
        for name, t, r in extrapolated:
            ax.plot(t, r["extrapolated"], "--", label=f"Richardson from {name} (p = {r['order']:.2f})")
        ax.set_xlim(0, max(tt[-1] for tt, _ in curves))
        ax.set_xlabel("t after the release [s]")
        ax.set_ylabel("vertical drop of the centre of mass [m]")
    s.figures.append(figure(os.path.join(out, "convergence_heinrich_submarine_slide.png"), draw))

    instant = 1.0
    reached = [k for k, (tt, _) in enumerate(curves) if tt[-1] + 1e-9 >= instant]
    x = np.arange(0.1, 3.9, 0.02)
    etas = {}
    for k in reached:
        h, r = runs[k]
        (_, ft, path), = nearest_frames(r.dir, [instant])
        xs, eta = free_surface_profile(read_vtp(path), h, min_density_ratio=0.5)  # without spray
        ok = np.isfinite(eta)
        etas[k] = np.interp(x, xs[ok], eta[ok])
    surfaces = []
    for k in range(len(runs) - 2):
        if not all(j in etas for j in (k, k + 1, k + 2)):
            continue
        name = "l0 = " + " / ".join(f"{h:g}" for h in spacings[k:k + 3]) + " m"
        surf = richardson(etas[k], etas[k + 1], etas[k + 2])
        s.check(f"{name}: free surface at t = {instant} s, RMS differences e1 / e2 over 0.1 <= x <= 3.9 m",
                f"{1000 * surf['e_coarse_medium']:.1f} / {1000 * surf['e_medium_fine']:.1f} mm", "", None)
        s.check(f"{name}: free surface at t = {instant} s, observed order", fmt_order(surf), "", None)
        if np.isfinite(surf["order"]) and surf["order"] >= MIN_ORDER:
            s.check(f"{name}: free surface at t = {instant} s, GCI (RMS)", f"{1000 * surf['gci']:.1f} mm", "", None)
            surfaces.append((name, surf))
    if etas:
        def draw_surface(ax):
            for k, eta in etas.items():
                ax.plot(x, eta, label=f"l0 = {spacings[k]:g} m")
            for name, surf in surfaces:
                ax.plot(x, surf["extrapolated"], "--", label=f"Richardson from {name}")
            ax.set_xlabel("x [m]")
            ax.set_ylabel(f"free surface y at t = {instant} s [m]")
        s.figures.append(figure(os.path.join(out, "convergence_heinrich_submarine_surface.png"), draw_surface,
                                size=(8, 3)))
    return s


def dam_break_convergence(runs, out):
    """The dam-break front at three spacings, against Martin & Moyce and between the spacings."""
    L, g = 0.146, 9.81
    T = np.linspace(0.0, 3.0, 151)
    fronts = []
    for h, r in runs:
        f = r.csv("probes/front.csv")
        fronts.append(np.interp(T, f["time"] * np.sqrt(2 * g / L), (f["front_m"] - 0.5 * h) / L))
    labels = " / ".join(f"L/{L / h:.0f}" for h, _ in runs)
    s = Section(f"Dam break: convergence in the spacing ({labels})", runs[-1][1],
                f"The front Z(T) of `cases/dam_break_2d` at l0 = {labels} (CFL 0.2), for T <= 3: against Martin & "
                "Moyce at each spacing, and between the spacings (observed order and Richardson estimate as in the "
                "slide's study). Reported numbers: the 10 % target is the dam-break section's.",
                others=[r for _, r in runs[:-1]])
    mm = ref("dam_break_2d", "martin_moyce_1952_surge_front_a225in_n2eq2.csv")
    for (h, _), z in zip(runs, fronts):
        e = curve_errors(T, z, mm["T"], mm["value"], window=(1e-9, 3.0))
        s.check(f"l0 = L/{L / h:.0f}: max error against Martin & Moyce (T <= 3)",
                f"{100 * e['max']:.1f} % at T = {e['t_max']:.2f}", "", None)
    whole = richardson(*fronts)
    s.check("front Z(T): RMS differences e1 / e2", f"{whole['e_coarse_medium']:.4f} / {whole['e_medium_fine']:.4f}",
            "", None)
    s.check("front Z(T): observed order", fmt_order(whole), "", None)
    for instant in (1.0, 2.0, 3.0):
        values = [float(np.interp(instant, T, z)) for z in fronts]
        r = richardson(*values)
        extra = (f"; p = {r['order']:.2f}" + (f", extrapolated {r['extrapolated']:.3f}" if r["order"] >= MIN_ORDER else "")
                 if np.isfinite(r["order"]) else "; not monotone: no order")
        s.check(f"Z at T = {instant}", " / ".join(f"{v:.3f}" for v in values) + extra, "", None)

    def draw(ax):
        for (h, _), z in zip(runs, fronts):
            ax.plot(T, z, label=f"l0 = L/{L / h:.0f}")
        if np.isfinite(whole["order"]) and whole["order"] >= MIN_ORDER:
            ax.plot(T, whole["extrapolated"], "k--", label="Richardson")
        ax.plot(mm["T"], mm["value"], "ks", label="Martin & Moyce 1952")
        label_axes(ax, "T = t sqrt(2g/L)", "Z = front / L", (0, 3.2), (1, 4))
    s.figures.append(figure(os.path.join(out, "convergence_dam_break_front.png"), draw))
    return s


def heinrich(run, out, name, drop_target, mu, l0, tag=""):
    b = run.csv("bodies/wedge.csv")
    s = Section(f"Heinrich (1992) {name} slide, l0 = {l0} m{' (CFL step)' if tag else ''} (`cases/heinrich_{name}`)", run,
                f"Wedge 0.5 m x 0.5 m, density 2000, mu = {mu}. Heinrich's measurements are not available: checked "
                f"are the landing (lowest corner drop {drop_target} m within one l0), the DEM overlap (< 0.1 l0), "
                "the no-drag bound, and the slide model fitted to the curve.")
    t, drop = b["time"] - release_time(run.dir), b["y_m"][0] - b["y_m"]  # t = 0 at the release
    overlap = b["max_overlap_m"].max()
    low = lowest_corner(run.dir, b)
    corner_drop = low[0] - low
    case = f"heinrich_{name}"
    t_corner, t_overlap, t_speed = (tolerance(case, k) for k in ("corner_drop", "overlap", "final_speed"))
    s.check("drop of the lowest corner at the end", f"{corner_drop[-1]:.4f} m", f"{drop_target} m +- {t_corner * l0:g}",
            abs(corner_drop[-1] - drop_target) <= t_corner * l0)
    s.check("centre-of-mass drop at the end", f"{drop[-1]:.4f} m", "", None)
    s.check("deepest DEM overlap", f"{overlap:.2e} m ({overlap / l0:.3f} l0)", f"< {t_overlap:g} l0",
            overlap < t_overlap * l0)
    speed = np.hypot(b["vx_m_s"], b["vy_m_s"])
    landed = corner_drop > drop_target - 0.5 * l0
    k_land = int(np.argmax(landed)) if landed.any() else len(t) - 1
    s.check("time to reach the floor (lowest corner within l0/2 of it)",
            f"{t[k_land]:.3f} s" if landed.any() else f"not reached by t = {t[-1]:.2f} s", "", None)
    s.check("final speed", f"{speed[-1]:.2e} m/s", f"< {t_speed:g} m/s", speed[-1] < t_speed)
    behind, inside, frames = leaks(run.dir, b, l0)
    s.check(f"fluid behind the ramp / inside the wedge by more than l0/2 (in {frames} frames)", f"{behind} / {inside}",
            "0 / 0", behind == 0 and inside == 0)
    a = ref(f"heinrich_{name}", "analytic_block_on_45deg_incline_coulomb.csv")
    bound_col = "vdrop_submerged_mu0.27_Cm0" if name == "submarine" else f"vdrop_dry_mu{mu}"
    m = t < t[k_land]
    bound = np.interp(t[m], a["t"], a[bound_col])
    slower = bool(np.all(drop[m] <= bound + 0.5 * l0))
    s.check(f"slower than the no-drag bound ({bound_col}) before landing", "yes" if slower else "no", "yes", slower)
    if name == "submarine":
        along = drop[m] / np.sin(np.pi / 4)
        cm, cd, rms = fit_slide_model(t[m], along, 2000, 1000, np.pi / 4, mu, 0.125, 0.5 * np.sqrt(0.5))
        s.check("fitted added-mass coefficient Cm (Watts' equation)", f"{cm:.2f}", "~1 typical", None)
        s.check("fitted drag coefficient Cd (frontal extent 0.354 m)", f"{cd:.2f}", "O(1) typical", None)
        s.check("misfit of the fitted model (RMS)", f"{rms * 1000:.1f} mm", "", None)
        s.notes.append("Watts' rigid-slide equation `(rho_s + Cm rho_w) V s'' = (rho_s - rho_w) V g (sin - mu cos) "
                       "- 1/2 rho_w Cd A s'^2`, per metre of width, fitted by least squares before landing "
                       "(tools/mpsdem_metrics.py).")

    def draw(ax):
        ax.plot(t, drop, "k-", lw=2, label="mpsdem")
        ax.plot(a["t"], a[bound_col], "--", label="analytic, no drag: " + bound_col)
        if name == "submarine":
            ax.plot(a["t"], a["vdrop_submerged_mu0.27_Cm1"], "--", label="analytic, no drag, Cm = 1")
        ax.set_ylim(0, 0.6)
        ax.set_xlim(0, t[-1])
        ax.set_xlabel("t after the release [s]")
        ax.set_ylabel("vertical drop of the centre of mass [m]")
    s.figures.append(figure(os.path.join(out, f"heinrich_{name}_{l0}{tag}_slide.png"), draw))
    times = (0.5, 1.0) if name == "submarine" else (0.6, 1.0, 1.5)
    times = [x for x in times if x <= t[-1] + 1e-9]

    def draw_surface(ax):
        for tt, ft, path in nearest_frames(run.dir, times):
            x, eta = free_surface_profile(read_vtp(path), l0)
            ax.plot(x, eta, label=f"t = {ft:.2f} s")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("free surface y [m]")
    s.figures.append(figure(os.path.join(out, f"heinrich_{name}_{l0}{tag}_surface.png"), draw_surface, size=(8, 3)))
    if l0 <= 0.01:  # the paper's Fig. 5 / Fig. 9: pressure at six instants
        instants = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5) if name == "submarine" else (0.5, 0.6, 0.7, 0.8, 1.0, 1.5)
        s.figures.append(pressure_panels(run.dir, os.path.join(out, f"heinrich_{name}_{l0}{tag}_pressure.png"),
                                         [x for x in instants if x <= t[-1] + 1e-9], l0))
    return s


def pressure_panels(run_dir, path, instants, l0):
    rows = len(instants) // 2 + len(instants) % 2
    fig, axes = plt.subplots(rows, 2, figsize=(11, 1.9 * rows), constrained_layout=True)
    frames = [(ft, read_vtp(fpath)) for tt, ft, fpath in nearest_frames(run_dir, instants)]
    vmax = 1.1 * max(np.percentile(f["pressure"][f["kind"] == KIND_FLUID], 99) for _, f in frames) / 1000.0
    for ax, (ft, f) in zip(axes.flat, frames):
        pts, kind, body = f["points"], f["kind"], f["body"]
        fl = kind == KIND_FLUID
        sc = ax.scatter(pts[fl, 0], pts[fl, 1], c=f["pressure"][fl] / 1000.0, s=1.2, cmap="jet", lw=0, vmin=0,
                        vmax=vmax)
        ax.scatter(pts[~fl & (body < 0), 0], pts[~fl & (body < 0), 1], c="k", s=1.0, lw=0)
        ax.scatter(pts[~fl & (body >= 0), 0], pts[~fl & (body >= 0), 1], c="0.4", s=1.0, lw=0)
        ax.set_aspect("equal")
        ax.set_xlim(0, 3.0)
        ax.set_ylim(-0.05, 1.15)
        ax.set_title(f"t = {ft:.2f} s", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.colorbar(sc, ax=axes, label="p [kPa]", shrink=0.8)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return os.path.basename(path)


ENET_GAUGES = (("gauge2", 1.469, 0.35), ("gauge3", 1.929, 0.0), ("gauge4", 1.929, 0.5))  # name, x, y in the tank [m]


def enet_grilli(runs, out, window=(0.0, 2.35), quiet=0.6):
    """Enet & Grilli (2007), the NTHMP benchmark 2 (cases/enet_grilli_2007): the surface elevation at
    gauges 2-4 against the measured records, over window (s after the release). runs: (label, Run),
    the first judged, the others reported. The records are smoothed by the 5-point moving average
    the benchmark's own comparison uses (NHWAVE's compare.m); each simulated gauge is zeroed at the
    release, each record by its mean over the first 0.5 s. Also reported: the largest |elevation|
    over the first `quiet` seconds, before the slide's waves reach the gauges (the records stay
    within 0.2 mm there), which shows the still water's own motion."""
    import tomllib
    data = ref("enet_grilli_2007", "enet_grilli_2007_BM2_d61_gauges.csv")
    t_m = data["t"]
    run = runs[0][1]
    with open(os.path.join(run.dir, "case.toml"), "rb") as f:
        case = tomllib.load(f)
    release = case["bodies"][0]["release_time"]
    start = {"fcc": "face-centred cubic", "square": "cubic"}[case["numerics"].get("initial_arrangement", "square")]
    targets = {k: tolerance("enet_grilli_2007", k) for k in ("extremes", "extreme_times", "nrmse")}
    s = Section("Enet & Grilli (2007): a 3D submarine slide's waves (`cases/enet_grilli_2007`)", run,
                "The NTHMP landslide benchmark 2: a quasi-Gaussian slide (b = 0.395 m, w = 0.680 m, T = 0.082 m) "
                "on its measured law of motion (ln cosh, u_t = 1.70 m/s, a0 = 1.12 m/s^2) down a 15 degree slope "
                "from a submergence of 61 mm; half the tank in 3D at l0 = 0.03 m, the water started on a "
                f"{start} lattice (the case's `numerics.initial_arrangement`). The measured elevations at "
                "gauges 2-4 (a measured file, 5-point moving average as the benchmark's comparison) against the "
                f"runs over {window[0]:g}-{window[1]:g} s after the release (the end wall's reflection can arrive "
                "after that: the case's README). Per gauge: the deepest trough and the highest crest in the "
                "window and their times, and the RMS difference over the window divided by the measured "
                "crest-to-trough range. Targets chosen before the first comparison "
                f"(reference/tolerances.toml). Reported beside them: the largest |elevation| over the first "
                f"{quiet:g} s, before the slide's waves reach the gauges, and the other runs."
                + gradient_note(run), others=[r for _, r in runs[1:]])
    curves = []
    for name, x, y in ENET_GAUGES:
        column = [c for c in data if c.startswith(name)][0]
        eta_m = 1e-3 * np.convolve(data[column], np.ones(5) / 5, mode="same")
        eta_m = eta_m - eta_m[t_m < 0.5].mean()
        w = (t_m >= window[0]) & (t_m <= window[1])
        rng = eta_m[w].max() - eta_m[w].min()
        quiet_m = float(np.abs(eta_m[t_m <= quiet]).max())
        sims = []
        for k, (label, r) in enumerate(runs):
            judged = k == 0
            g = r.csv(f"probes/{name}.csv")
            t_s = g["time"] - release
            eta_s = g["elevation_m"] - np.interp(0.0, t_s, g["elevation_m"])
            sims.append((label, t_s, eta_s))
            ws = (t_s >= window[0]) & (t_s <= window[1])
            within = w & (t_m <= t_s.max())
            sim_at = np.interp(t_m[within], t_s, eta_s)
            nrmse = float(np.sqrt(np.mean((sim_at - eta_m[within]) ** 2)) / rng)
            for kind, pick in (("trough", np.argmin), ("crest", np.argmax)):
                km, ks = int(pick(eta_m[w])), int(pick(eta_s[ws]))
                vm, tm_ = eta_m[w][km], t_m[w][km]
                vs, ts_ = eta_s[ws][ks], t_s[ws][ks]
                rel = (vs - vm) / abs(vm)
                s.check(f"{name}: {kind} ({label})", f"{1e3 * vs:+.1f} mm at {ts_:.3f} s (measured {1e3 * vm:+.1f} mm "
                        f"at {tm_:.3f} s): {100 * rel:+.0f} %, {ts_ - tm_:+.3f} s",
                        f"+-{pct(targets['extremes'])}, +-{targets['extreme_times']:g} s" if judged else "",
                        (abs(rel) <= targets["extremes"] and abs(ts_ - tm_) <= targets["extreme_times"]) if judged else None)
            s.check(f"{name}: RMS difference / measured range ({label})",
                    f"{nrmse:.3f} (range {1e3 * rng:.1f} mm; to {min(window[1], t_s.max()):.2f} s)",
                    f"<= {targets['nrmse']:g}" if judged else "", nrmse <= targets["nrmse"] if judged else None)
            quiet_s = float(np.abs(eta_s[(t_s >= 0) & (t_s <= quiet)]).max())
            s.check(f"{name}: largest elevation over 0-{quiet:g} s ({label})",
                    f"{1e3 * quiet_s:.1f} mm (measured {1e3 * quiet_m:.1f} mm)", "", None)
        curves.append((name, x, y, t_m, eta_m, sims))

    path = os.path.join(out, "enet_grilli_2007.png")
    fig, axes = plt.subplots(len(curves), 1, sharex=True, figsize=(7, 7), constrained_layout=True)
    for ax, (name, x, y, t_, eta_, sims) in zip(axes, curves):
        ax.plot(t_, 1e3 * eta_, "k-", lw=1.0, label="measured (Enet & Grilli 2007)")
        for k, (label, t_s, eta_s) in enumerate(sims):
            ax.plot(t_s, 1e3 * eta_s, f"C{k}-", lw=0.9, label=f"mpsdem, {label}")
        ax.axvspan(window[1], 3.2, color="0.9", zorder=0)
        ax.set_ylabel(f"{name} [mm]\n(x {x:g}, y {y:g} m)")
        ax.set_xlim(0.0, 3.2)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("t after the release [s]")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    s.figures.append(os.path.basename(path))
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="test-suite spacings only (about 15 minutes)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--mpsdem", default=os.path.join(ROOT, "build", "mpsdem"))
    ap.add_argument("--convergence", action="store_true",
                    help="only the spacing convergence study (about 1.5 hours), into validation/report/convergence")
    ap.add_argument("--out", default=None, help="report folder (default validation/report, or its convergence/)")
    ap.add_argument("--report-only", action="store_true", help="rebuild the report from the runs already in validation/runs")
    ap.add_argument("--only", default="", help="KEY[,KEY]: rerun and rebuild only these sections of the existing report, "
                    "keeping the others as they are")
    args = ap.parse_args()
    out = args.out or os.path.join(ROOT, "validation", "report", *(["convergence"] if args.convergence else []))
    os.makedirs(out, exist_ok=True)
    run_root = os.path.join(ROOT, "validation", "runs")
    runs = {
        "dam_break": Run("dam_break", "dam_break_2d/case.toml", ["numerics.spacing=0.0073", "time.end=0.28",
                                                                  "output.interval=0.14"], run_root),
        "lobovsky": Run("lobovsky", "dam_break_lobovsky_2d/case.toml", ["numerics.spacing=0.01", "time.end=0.7",
                                                                         "output.interval=0.35"], run_root),
        "dry_027": Run("dry_027", "sliding_block_dry/case.toml", ["dem.contacts[0].friction=0.27"], run_root),
        "dry_036": Run("dry_036", "sliding_block_dry/case.toml", ["dem.contacts[0].friction=0.36"], run_root),
    }
    runs["hydro_2d"] = Run("hydro_2d", "hydrostatic_2d/case.toml", ["output.interval=0.01"], run_root)
    runs["hydro_3d"] = Run("hydro_3d", "hydrostatic_3d/case.toml", ["output.interval=0.01"], run_root)
    runs["float_500"] = Run("float_500", "floating_block/case.toml", ["numerics.spacing=0.01", "time.end=1.5",
                                                                     "output.interval=0.02"], run_root)
    runs["block_floor"] = Run("block_floor", "block_on_floor/case.toml", [], run_root)
    for e in (0.2, 0.5, 0.9):
        runs[f"rest_{e}"] = Run(f"rest_{e}", "restitution/case.toml", [f"dem.contacts[0].restitution={e}"], run_root)
    for e, ratio in COLLISIONS:
        runs[f"collide_{e}_{ratio:g}"] = Run(f"collide_{e}_{ratio:g}", "body_contact/case.toml",
                                             [f"dem.contacts[0].restitution={e}", f"bodies[1].density={2000 * ratio:g}"],
                                             run_root)
    runs["stack"] = Run("stack", "body_contact/stack.toml", [], run_root)
    for file, mu in DRY_3D:
        runs[f"dry3d_{file}_{mu}"] = Run(f"dry3d_{file.split('.')[0]}_{mu}", f"sliding_block_dry/{file}",
                                         [f"dem.contacts[0].friction={mu}"], run_root)
    for e in (0.2, 0.5, 0.9):
        runs[f"collide3d_{e}"] = Run(f"collide3d_{e}", "body_contact/box_3d.toml", [f"dem.contacts[0].restitution={e}"],
                                     run_root)
    runs["float_3d"] = Run("float_3d", "floating_block/box_3d.toml", [], run_root)
    runs["stack_slide"] = Run("stack_slide", "body_contact/stack.toml", SLIDE_ON_BLOCK, run_root)
    # Heinrich end times: the release (0.2 s, bodies[0].release_time) plus the slide.
    runs["sub_0.02"] = Run("sub_0.02", "heinrich_submarine/case.toml", HEINRICH_COARSE + ["time.end=2.0"], run_root)
    runs["aer_0.02"] = Run("aer_0.02", "heinrich_subaerial/case.toml", HEINRICH_COARSE + ["time.end=1.7"], run_root)
    runs["two_slides"] = Run("two_slides", "two_slides/case.toml", HEINRICH_COARSE + ["time.end=2.0"], run_root)
    runs["wavemaker"] = Run("wavemaker", "piston_wavemaker/case.toml", ["time.end=5.0"], run_root)
    runs["standing_wave"] = Run("standing_wave", "standing_wave/case.toml", [], run_root)
    runs["qiu"] = Run("qiu", "floating_block/qiu2017.toml", [], run_root)
    if not args.quick:
        for dt in STUDY_STEPS + (STUDY_NEIGHBOUR_STEP,):
            runs[f"sub_0.02_dt{dt}"] = Run(f"sub_0.02_dt{dt}", "heinrich_submarine/case.toml",
                                           ["numerics.spacing=0.02", f"time.dt={dt}", "time.end=1.0"], run_root)
        # Ended where the coarse run ends (1.8 s after the release): the wedge lands at ~1.3 s and
        # then slides on along the floor for a few tenths of a second before it is at rest.
        runs["sub_0.01"] = Run("sub_0.01", "heinrich_submarine/case.toml", ["time.end=2.0"], run_root)
        runs["standing_wave_0.005"] = Run("standing_wave_0.005", "standing_wave/case.toml", STANDING_WAVE_FINE, run_root)
        runs["standing_wave_3d"] = Run("standing_wave_3d", "standing_wave/tank_3d.toml", [], run_root)
        runs["aer_0.01"] = Run("aer_0.01", "heinrich_subaerial/case.toml", ["time.end=1.7"], run_root)
        runs["sub_0.01_cfl"] = Run("sub_0.01_cfl", "heinrich_submarine/case.toml",
                                   ["time.end=2.0", "time.dt=", "time.cfl=0.2", "time.dt_max=5e-4"], run_root)
        runs["enet_grilli"] = Run("enet_grilli", "enet_grilli_2007/case.toml", [], run_root)
        # The case's two factors apart (docs/validation.md): the cubic start with the paper's gradient,
        # and the cubic start with the corrected gradient.
        runs["enet_grilli_cubic"] = Run("enet_grilli_cubic", "enet_grilli_2007/case.toml",
                                        ["numerics.initial_arrangement=square", "time.end=2.96"], run_root)
        runs["enet_grilli_cubic_pairs"] = Run("enet_grilli_cubic_pairs", "enet_grilli_2007/case.toml",
                                              ["numerics.initial_arrangement=square",
                                               "numerics.gradient_correction=moment_matrix_pairs", "time.end=2.96"],
                                              run_root)
    convergence = {}
    if args.convergence:
        for h in CONVERGENCE_SLIDE:
            convergence[f"conv_sub_{h:g}"] = (h, Run(f"conv_sub_{h:g}", "heinrich_submarine/case.toml",
                                                     [f"numerics.spacing={h:g}", "time.dt=", "time.cfl=0.2",
                                                      f"time.dt_max={h / 20:g}", "time.end=1.2"], run_root))
        for h in CONVERGENCE_DAM_BREAK:
            convergence[f"conv_dam_{h:g}"] = (h, Run(f"conv_dam_{h:g}", "dam_break_2d/case.toml",
                                                     [f"numerics.spacing={h:g}", "time.end=0.28",
                                                      "output.interval=0.14"], run_root))
    if args.convergence:
        runs = {}
    runs.update({key: r for key, (_, r) in convergence.items()})
    # Sections: (key, the runs it reads, builder), in the report's order.
    sections_def = [] if args.convergence else [
        ("hydro_2d", ["hydro_2d"], lambda: hydrostatic(runs["hydro_2d"], out, 2, 0.5, 0.5, 0.01)),
        ("hydro_3d", ["hydro_3d"], lambda: hydrostatic(runs["hydro_3d"], out, 3, 0.1, 0.1, 0.01)),
        ("dam_break", ["dam_break"], lambda: dam_break(runs["dam_break"], out)),
        ("lobovsky", ["lobovsky"], lambda: lobovsky(runs["lobovsky"], out)),
        ("dry_incline", ["dry_027", "dry_036"], lambda: dry_incline([runs["dry_027"], runs["dry_036"]], out)),
        ("restitution", [f"rest_{e}" for e in (0.2, 0.5, 0.9)],
         lambda: restitution([runs[f"rest_{e}"] for e in (0.2, 0.5, 0.9)], out)),
        ("body_contact", [f"collide_{e}_{r:g}" for e, r in COLLISIONS] + ["stack", "stack_slide"],
         lambda: body_contact([(e, r, runs[f"collide_{e}_{r:g}"]) for e, r in COLLISIONS], runs["stack"],
                              runs["stack_slide"], out)),
        ("flotation", ["float_500"], lambda: flotation(runs["float_500"], out, 0.01)),
        ("bodies_3d", [f"dry3d_{file}_{mu}" for file, mu in DRY_3D] + [f"collide3d_{e}" for e in (0.2, 0.5, 0.9)]
         + ["float_3d"],
         lambda: bodies_3d([(file, mu, runs[f"dry3d_{file}_{mu}"]) for file, mu in DRY_3D],
                           [(e, runs[f"collide3d_{e}"]) for e in (0.2, 0.5, 0.9)], runs["float_3d"], out)),
        ("block_on_floor", ["block_floor"], lambda: block_on_floor(runs["block_floor"], out)),
        ("sub_0.02", ["sub_0.02"], lambda: heinrich(runs["sub_0.02"], out, "submarine", 0.49, 0.27, 0.02)),
        ("aer_0.02", ["aer_0.02"], lambda: heinrich(runs["aer_0.02"], out, "subaerial", 0.40, 0.36, 0.02)),
        ("two_slides", ["two_slides"], lambda: two_slides(runs["two_slides"], out, 0.02)),
        ("wavemaker", ["wavemaker"], lambda: wavemaker(runs["wavemaker"], out)),
        ("standing_wave", ["standing_wave"], lambda: standing_wave(runs["standing_wave"], out)),
        ("qiu", ["qiu"], lambda: qiu(runs["qiu"], out)),
    ]
    if convergence:
        sections_def += [
            ("convergence_slide", [f"conv_sub_{h:g}" for h in CONVERGENCE_SLIDE],
             lambda: slide_convergence([convergence[f"conv_sub_{h:g}"] for h in CONVERGENCE_SLIDE], out)),
            ("convergence_dam_break", [f"conv_dam_{h:g}" for h in CONVERGENCE_DAM_BREAK],
             lambda: dam_break_convergence([convergence[f"conv_dam_{h:g}"] for h in CONVERGENCE_DAM_BREAK], out))]
    # Only the full run makes these (defined in every mode: --quick --only keeps them in the report).
    full_def = [
        ("sub_0.01", ["sub_0.01"], lambda: heinrich(runs["sub_0.01"], out, "submarine", 0.49, 0.27, 0.01)),
        ("sub_0.01_cfl", ["sub_0.01_cfl"],
         lambda: heinrich(runs["sub_0.01_cfl"], out, "submarine", 0.49, 0.27, 0.01, "_cfl")),
        ("step_comparison", ["sub_0.01", "sub_0.01_cfl"],
         lambda: step_comparison(runs["sub_0.01"], runs["sub_0.01_cfl"], out)),
        ("step_study", ["sub_0.02"] + [f"sub_0.02_dt{dt}" for dt in STUDY_STEPS + (STUDY_NEIGHBOUR_STEP,)],
         lambda: step_study([("CFL 0.2, dt <= 5e-4 s", runs["sub_0.02"])] +
                            [(f"dt = {dt} s", runs[f"sub_0.02_dt{dt}"]) for dt in STUDY_STEPS], out,
                            (f"dt = {STUDY_NEIGHBOUR_STEP} s", runs[f"sub_0.02_dt{STUDY_NEIGHBOUR_STEP}"]))),
        ("aer_0.01", ["aer_0.01"], lambda: heinrich(runs["aer_0.01"], out, "subaerial", 0.40, 0.36, 0.01)),
        ("standing_wave_0.005", ["standing_wave_0.005"],
         lambda: standing_wave(runs["standing_wave_0.005"], out, "_0.005")),
        ("standing_wave_3d", ["standing_wave_3d"], lambda: standing_wave(runs["standing_wave_3d"], out, "_3d")),
        ("enet_grilli", ["enet_grilli", "enet_grilli_cubic", "enet_grilli_cubic_pairs"],
         lambda: enet_grilli([("the case", runs["enet_grilli"]),
                              ("cubic start", runs["enet_grilli_cubic"]),
                              ("cubic start, corrected gradient", runs["enet_grilli_cubic_pairs"])], out))]
    if not args.quick and not args.convergence:
        sections_def += full_def
    only = [k for k in args.only.split(",") if k] if args.only else []
    unknown = [k for k in only if k not in [key for key, _, _ in sections_def]]
    if unknown:
        sys.exit(f"validate: --only: no section {', '.join(unknown)} in this mode (sections: "
                 f"{', '.join(key for key, _, _ in sections_def)})")
    # The sections this version makes (the full run's too, so that --quick --only keeps them): --only
    # drops the report's others.
    known = [key for key, _, _ in sections_def] + [key for key, _, _ in full_def if args.quick]
    if only:
        sections_def = [d for d in sections_def if d[0] in only]
        runs = {k: runs[k] for k in sorted({r for _, keys, _ in sections_def for r in keys})}
    full = "" if args.quick or args.convergence or only else " (about 5 hours on 2 cores)"
    print(f"validate: {len(runs)} runs, {args.jobs} at a time{full}",
          flush=True)
    t0 = time.time()
    if args.report_only:
        for r in runs.values():
            r.ok = os.path.isfile(os.path.join(r.dir, "series.pvd"))
            r.wall = r.info().get("wall_time_s", float("nan")) if r.ok else 0.0
    with cf.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        # the longest first
        order = [] if args.report_only else sorted(runs.values(), key=lambda r: ("heinrich" not in r.case, r.key))
        for r in cf.as_completed([pool.submit(r.execute, args.mpsdem) for r in order]):
            r = r.result()
            print(f"  {r.key}: {'ok' if r.ok else 'FAILED'} in {r.wall:.0f} s ({time.time() - t0:.0f} s elapsed)",
                  flush=True)
            if not r.ok:
                print(r.log[-2000:])
    built = []  # (key, Section)
    for key, _, b in sections_def:
        try:
            built.append((key, b()))
        except Exception as e:  # a failed run or a missing file: the report says so
            print(f"validate: section {key} could not be built: {e!r}")
    flags = f"{' --quick' if args.quick else ''}{' --convergence' if args.convergence else ''}"
    stamp = time.strftime('%Y-%m-%d %H:%M')
    if args.report_only:  # the runs may be older than the report: their builds are listed below
        made = (f"Rebuilt by `scripts/validate{flags} --report-only` on {stamp} from the "
                "runs in validation/runs, each made by `scripts/validate` or by its section's reproduce command")
    else:
        made = f"Generated by `scripts/validate{flags}` on {stamp}"
    blocks = [(key, s.passed(), s.markdown(args.mpsdem), s.builds()) for key, s in built]
    path = os.path.join(out, "README.md")
    if only:  # the other sections, their verdicts and the builds that ran them, from the report as it was
        with open(path) as f:
            old = parse_report(f.read())
        new = {b[0]: b for b in blocks}
        gone = [b[0] for b in old["sections"] if b[0] not in known]
        if gone:
            print(f"validate: dropped the report's sections {', '.join(gone)}, which this version no longer makes")
        blocks = [new.get(b[0], b) for b in old["sections"] if b[0] in known]
        blocks += [new[k] for k in only if k not in [b[0] for b in old["sections"]]]
        made = old["made"]
        how = f"scripts/validate{flags}{' --report-only' if args.report_only else ''} --only {','.join(only)}"
        rebuilt = current_rebuilds(old["rebuilt"] + [f"Sections {', '.join(only)} rebuilt by `{how}` on {stamp}, the "
                                                     "others as they were."], [b[0] for b in blocks])
    head = ["# Validation report", "",
            f"{made} ({os.cpu_count()} cores, each case on one thread). Numbers of the C++ tests (tests/physics) use the "
            "same settings; the tests' own output is in `ctest -V`.", ""]
    head += [line + "\n" for line in rebuilt] if only else []
    builds = sorted({b for _, _, _, section_builds in blocks for b in section_builds})
    head += [f"Program version (git describe of the build that ran the cases): {', '.join(builds)}.", ""]
    if not args.convergence and os.path.isfile(os.path.join(out, "convergence", "README.md")):
        head += ["The spacing convergence study (`scripts/validate --convergence`) is in "
                 "[convergence/README.md](convergence/README.md).", ""]
    head += ["| case | result |", "|---|---|"]
    head += [f"| {section_title(text)} | {'pass' if passed else '**fail**'} |" for _, passed, text, _ in blocks]
    body = [f"{SECTION_MARK.format(key=key, result='pass' if passed else 'fail', builds=','.join(b) or '?')}\n{text}"
            for key, passed, text, b in blocks]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(head) + "\n\n" + "\n".join(body))
    os.replace(tmp, path)
    print(f"validate: wrote {os.path.relpath(path, ROOT)} "
          f"({sum(passed for _, passed, _, _ in blocks)} of {len(blocks)} sections pass)")


SECTION_MARK = "<!-- section {key} {result} {builds} -->"  # before each section: what --only reads back


def current_rebuilds(sentences, keys):
    """The --only sentences (oldest first) that still say where a section of the report (keys) comes
    from: one is dropped when every section it names is gone or was rebuilt by a later one."""
    kept, covered = [], set()
    for sentence in reversed(sentences):
        named = set(re.match(r"Sections (.*?) rebuilt by", sentence).group(1).split(", "))
        if (named & set(keys)) - covered:
            kept.append(sentence)
        covered |= named
    return kept[::-1]


def section_title(text):
    """The title of a section's Markdown (its first '## ' line)."""
    return next(line[3:] for line in text.splitlines() if line.startswith("## "))


def parse_report(text):
    """A report written by main(), read back for --only: dict made (the generation sentence), rebuilt
    (the sentences of earlier --only runs), sections [(key, passed, markdown, builds)] in order
    (builds: the program versions that ran the section's runs)."""
    made = re.search(r"^((?:Generated|Rebuilt) by .*?) \(\d+ cores", text, re.M)
    parts = re.split(r"^<!-- section (\S+) (pass|fail) (\S+) -->\n", text, flags=re.M)
    if len(parts) < 5 or not made:
        raise SystemExit("validate: --only needs a report written with section markers (rebuild it whole first)")
    sections = [(parts[i], parts[i + 1] == "pass", parts[i + 3].rstrip("\n") + "\n", parts[i + 2].split(","))
                for i in range(1, len(parts) - 1, 4)]
    rebuilt = re.findall(r"^Sections .* rebuilt by .*$", text, re.M)
    return {"made": made.group(1), "rebuilt": rebuilt, "sections": sections}


if __name__ == "__main__":
    sys.exit(main())
