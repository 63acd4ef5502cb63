#!/usr/bin/python3
"""Draws the figures of Lee (2012) from the apogee command-line tool.

    /usr/bin/python3 scripts/plot_figures.py [--out DIR] [--svg] [--spec FILE]
                                             [--apogee PATH] [--set PATH=VALUE ...]
                                             [--phi=FROM:TO:STEP] [--only NAME ...]

Use Debian's Python (/usr/bin/python3, package python3-matplotlib; `scripts/setup --with-plots`
installs it); `scripts/figures` is the one command that builds apogee and regenerates every figure.

Figures (the paper's results section, 4.1 and 4.2):
  fig1_constant_q_burn     velocity and altitude during the burn, constant q: closed form (lines)
                           and the implicit scheme Eq. 17 (markers), one colour per case
  fig2_constant_q_phi      apogee against phi (Eq. 30), constant q, the optimum at phi = 0
  fig3_constant_mdot_burn  as fig1 for constant mass flow: approximate solution Eqs. 10-13 (lines)
                           and the implicit scheme (markers)
  fig4_constant_mdot_phi   apogee against phi (Eq. 31), constant mass flow: implicit scheme (solid)
                           and the approximate model (dashed), the optimum at phi = 0
Figures beyond the paper are registered in FIGURES with a probe of the binary (`supported`);
a figure whose probe fails is skipped with a note, so the script runs against older binaries:
  fig5_goddard_vs_simple   the optimal (Goddard) thrust program against constant q and constant
                           mass flow; drawn once `apogee simulate --help` offers an `optimal` strategy

To add a figure: write `def figN_name(ctx): ...` returning a matplotlib Figure (ctx.apogee(...)
runs the binary with the common arguments and returns parsed JSON), and append
Figure("figN_name", figN_name, supported=<probe>) to FIGURES. Probes receive ctx and return
None when the figure can be drawn, or the reason it cannot.

Output is deterministic: Agg backend, a fixed style (set below, independent of any matplotlibrc),
fixed size and DPI, no Software/Date metadata, fixed SVG hash salt.
"""

import argparse
import json
import math
import os
import subprocess
import sys
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DPI = 150
WIDE = (10.0, 4.2)   # two panels side by side
SINGLE = (6.4, 4.6)  # one panel
MARKERS_PER_CURVE = 12
OPTIMUM_STYLE = dict(color="black", linestyle=(0, (6, 3)), linewidth=1.0)
APPROXIMATE_STYLE = dict(linestyle=(0, (2.5, 1.5)), linewidth=1.3)
PNG_METADATA = {"Software": None}
SVG_METADATA = {"Date": None, "Creator": None, "Format": None, "Type": None}


def apply_style():
    """One look for every figure, whatever the local matplotlibrc says."""
    matplotlib.rcdefaults()
    matplotlib.rcParams.update({
        "font.family": "DejaVu Sans",
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "axes.grid": True,
        "grid.color": "0.85",
        "grid.linewidth": 0.6,
        "axes.prop_cycle": matplotlib.cycler(color=[
            "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2"]),
        "lines.linewidth": 1.6,
        "lines.markersize": 5,
        "legend.fontsize": 9,
        "legend.frameon": True,
        "legend.framealpha": 0.9,
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "savefig.bbox": "tight",
        "savefig.pad_inches": 0.08,
        "svg.hashsalt": "apogee",
        "svg.fonttype": "path",
        "path.simplify": False,
    })


class ApogeeError(RuntimeError):
    pass


@dataclass
class Context:
    binary: str
    spec: Optional[str]
    sets: List[str]
    phi: str
    _cache: Dict[tuple, object] = field(default_factory=dict)

    def run(self, *args, extra_sets=(), check=True):
        cmd = [self.binary, *args]
        for s in list(self.sets) + list(extra_sets):
            cmd += ["--set", s]
        if self.spec:
            cmd.append(self.spec)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if check and proc.returncode != 0:
            raise ApogeeError(f"{' '.join(cmd)} failed (exit {proc.returncode}): "
                              f"{proc.stderr.strip()}")
        return proc

    def apogee(self, *args, extra_sets=()):
        """Runs `apogee ARGS --format json [--set ...] [spec]` and returns the parsed JSON (cached)."""
        key = (args, tuple(extra_sets))
        if key not in self._cache:
            proc = self.run(*args, "--format", "json", extra_sets=extra_sets)
            self._cache[key] = json.loads(proc.stdout)
        return self._cache[key]

    def help_text(self, *subcommand):
        key = ("help",) + subcommand
        if key not in self._cache:
            proc = subprocess.run([self.binary, *subcommand, "--help"], capture_output=True, text=True)
            self._cache[key] = proc.stdout + proc.stderr
        return self._cache[key]

    def cases(self):
        """The cases of the run (optimize output): parameters and derived quantities, in order."""
        return self.apogee("optimize", "--quiet")["cases"]


# ---------------------------------------------------------------------------------------------
# Helpers


def case_label(case):
    """'r = 4' for the mass ratio, plus any other swept parameter."""
    derived = case.get("derived", {})
    parts = []
    if "mass_ratio" in derived:
        parts.append(f"r = {derived['mass_ratio']:g}")
    for key, value in case.get("parameters", {}).items():
        if key == "vehicle.mass_ratio":
            continue
        short = key.split(".")[-1]
        parts.append(f"{short} = {value:g}" if isinstance(value, (int, float)) else f"{short} = {value}")
    return ", ".join(parts) if parts else f"case {case.get('case', '?')}"


def labels_by_case(ctx):
    return {c["case"]: case_label(c) for c in ctx.cases()}


def colour(i):
    cycle = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    return cycle[i % len(cycle)]


def num(x):
    return math.nan if x is None else float(x)


def burn_rows(series):
    """Indices of the burn phase in a simulate series."""
    return [i for i, p in enumerate(series["phase"]) if p == "burn"]


def pick(series, idx, name):
    return [num(series[name][i]) for i in idx]


def markevery(n):
    return max(1, n // MARKERS_PER_CURVE)


def parse_phi(spec):
    lo, hi, step = (float(x) for x in spec.split(":"))
    if step <= 0 or hi < lo:
        raise SystemExit(f"plot_figures.py: bad --phi {spec} (FROM:TO:STEP, FROM <= TO, STEP > 0)")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    return [round(lo + i * step, 10) for i in range(count)]


def style_legend_handles(entries):
    return [Line2D([], [], color="0.25", **style) for style in entries]


# ---------------------------------------------------------------------------------------------
# Burn figures (1 and 3)


def burn_figure(ctx, strategy, model_key, model_name, title):
    data = ctx.apogee("simulate", "--strategy", strategy)
    labels = labels_by_case(ctx)
    fig, (ax_v, ax_h) = plt.subplots(1, 2, figsize=WIDE)
    for i, case in enumerate(data["cases"]):
        s = case["series"]
        idx = burn_rows(s)
        t = pick(s, idx, "t_s")
        c = colour(i)
        label = labels.get(case["case"], case_label(case))
        every = markevery(len(idx))
        for ax, quantity, scale in ((ax_v, "v", 1.0), (ax_h, "h", 1e-3)):
            unit = "m_s" if quantity == "v" else "m"
            # The common column (the implicit scheme in the paper's model, the adaptive integrator
            # in the others) and, where the model has one, the closed-form or approximate
            # solution beside it (an extra column).
            extra = f"{quantity}_{model_key}_{unit}"
            integrated = [y * scale for y in pick(s, idx, f"{quantity}_{unit}")]
            if extra in s:
                ax.plot(t, [y * scale for y in pick(s, idx, extra)], color=c, label=label)
                ax.plot(t, integrated, linestyle="none", marker="o", markerfacecolor="none",
                        markeredgecolor=c, markeredgewidth=1.0, markevery=every)
            else:
                ax.plot(t, integrated, color=c, label=label)
    ax_v.set_xlabel("Time t (s)")
    ax_v.set_ylabel("Velocity v (m/s)")
    ax_v.set_title("(a) velocity during the burn")
    ax_h.set_xlabel("Time t (s)")
    ax_h.set_ylabel("Altitude h (km)")
    ax_h.set_title("(b) altitude during the burn")
    for ax in (ax_v, ax_h):
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
    cases_legend = ax_v.legend(loc="lower right", title="mass ratio")
    ax_v.add_artist(cases_legend)
    ax_h.legend(style_legend_handles([dict(linestyle="-"),
                                      dict(linestyle="none", marker="o", markerfacecolor="none")]),
                [model_name, "implicit scheme (Eq. 17)"], loc="upper left")
    fig.suptitle(title)
    return fig


def fig1_constant_q_burn(ctx):
    return burn_figure(ctx, "constant-q", "closed_form", "closed form (Eqs. 5-9)",
                       "Fig. 1  Constant q: burn at each case's optimum")


def fig3_constant_mdot_burn(ctx):
    return burn_figure(ctx, "constant-mdot", "approximate", "approximate (Eqs. 10-13)",
                       "Fig. 3  Constant mass flow: burn at each case's optimum")


# ---------------------------------------------------------------------------------------------
# Apogee against phi (figures 2 and 4)


def curve_cases(ctx, strategy):
    """Curve output per case. The tool refuses a whole range when one phi is out of reach (e.g. a
    burnout velocity too low for any constant flow above the lift-off flow); then each case is run
    alone, point by point, and the unreachable points are left out (noted on stderr)."""
    args = ("curve", "--strategy", strategy, "--phi", ctx.phi)
    try:
        return ctx.apogee(*args)["cases"]
    except ApogeeError as whole_error:
        first_error = str(whole_error)
    cases = []
    for case in ctx.cases():
        pin = [f"{k}={v}" for k, v in case["parameters"].items()]
        try:
            got = ctx.apogee(*args, extra_sets=pin)["cases"][0]
        except ApogeeError:
            got = None
            points, skipped = [], []
            for phi in parse_phi(ctx.phi):
                try:
                    one = ctx.apogee("curve", "--strategy", strategy, "--phi", f"{phi:g}:{phi:g}:1",
                                     extra_sets=pin)["cases"][0]
                except ApogeeError:
                    skipped.append(phi)
                    continue
                got = got or one
                points += one["points"]
            if got is None:
                raise ApogeeError(first_error)
            got = dict(got, points=points)
            if skipped:
                print(f"plot_figures.py: {strategy} {case_label(case)}: phi {min(skipped):g} to "
                      f"{max(skipped):g} % out of reach, left out ({len(skipped)} points)",
                      file=sys.stderr)
        got = dict(got, case=case["case"])
        cases.append(got)
    return cases


def phi_figure(ctx, strategy, title, approximate):
    labels = labels_by_case(ctx)
    fig, ax = plt.subplots(figsize=SINGLE)
    for i, case in enumerate(curve_cases(ctx, strategy)):
        pts = case["points"]
        phi = [num(p["phi_percent"]) for p in pts]
        apogee_km = [num(p["apogee_m"]) * 1e-3 for p in pts]
        c = colour(i)
        ax.plot(phi, apogee_km, color=c, label=labels.get(case["case"], case_label(case)))
        if approximate:
            approx_km = [num(p.get("approximate_apogee_m")) * 1e-3 for p in pts]
            ax.plot(phi, approx_km, color=c, **APPROXIMATE_STYLE)
    ax.axvline(0.0, **OPTIMUM_STYLE)
    ax.set_xlabel(r"$\phi$ (%)")
    ax.set_ylabel("Apogee (km)")
    ax.set_title(title)
    handles, names = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], **OPTIMUM_STYLE))
    names.append(r"optimum (Eq. 20b), $\phi$ = 0")
    if approximate:
        handles += style_legend_handles([dict(linestyle="-"), APPROXIMATE_STYLE])
        names += ["implicit scheme (Eq. 17)", "approximate model (Eqs. 10-13)"]
    ax.legend(handles, names, loc="lower center", ncol=2 if approximate else 1)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo - 0.25 * (hi - lo), hi)  # room for the legend below the curves
    return fig


def fig2_constant_q_phi(ctx):
    return phi_figure(ctx, "constant-q",
                      r"Fig. 2  Constant q: apogee against $\phi = (q - q_{opt})/q_{opt}$ (Eq. 30)",
                      approximate=False)


def fig4_constant_mdot_phi(ctx):
    return phi_figure(ctx, "constant-mdot",
                      r"Fig. 4  Constant mass flow: apogee against $\phi = (v_r - v_{r,opt})/v_{r,opt}$"
                      " (Eq. 31)", approximate=True)


# ---------------------------------------------------------------------------------------------
# Beyond the paper (drawn when the binary supports them)


def strategy_supported(name):
    def probe(ctx):
        text = ctx.help_text("simulate")
        return None if name in text else f"`apogee simulate --help` offers no '{name}' strategy yet"
    return probe


def fig5_goddard_vs_simple(ctx):
    """The optimal (Goddard) program against the paper's two simple strategies, each at its own
    optimum, over the whole flight (burn and coast), one panel per quantity, first case only
    (the line style tells the strategy; a colour per case when there are several)."""
    strategies = [("constant-q", "constant q", "-"), ("constant-mdot", "constant mass flow", "--"),
                  ("optimal", "optimal program (Goddard)", "-")]
    labels = labels_by_case(ctx)
    fig, (ax_v, ax_h) = plt.subplots(1, 2, figsize=WIDE)
    widths = {"optimal": 2.4}
    for strategy, name, ls in strategies:
        data = ctx.apogee("simulate", "--strategy", strategy)
        for i, case in enumerate(data["cases"]):
            s = case["series"]
            t = [num(x) for x in s["t_s"]]
            v = [num(x) for x in s["v_m_s"]]
            h = [num(x) * 1e-3 for x in s["h_m"]]
            kw = dict(color=colour(i), linestyle=ls, linewidth=widths.get(strategy, 1.4),
                      alpha=1.0 if strategy == "optimal" else 0.8)
            ax_v.plot(t, v, **kw)
            ax_h.plot(t, h, **kw)
    ax_v.set_xlabel("Time t (s)")
    ax_v.set_ylabel("Velocity v (m/s)")
    ax_v.set_title("(a) velocity")
    ax_h.set_xlabel("Time t (s)")
    ax_h.set_ylabel("Altitude h (km)")
    ax_h.set_title("(b) altitude, burn and coast")
    for ax in (ax_v, ax_h):
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
    n = len(ctx.cases())
    case_handles = [Line2D([], [], color=colour(i)) for i in range(n)]
    leg = ax_v.legend(case_handles, [labels[c["case"]] for c in ctx.cases()], loc="upper right",
                      title="mass ratio")
    ax_v.add_artist(leg)
    ax_h.legend(style_legend_handles([dict(linestyle=ls, linewidth=widths.get(st, 1.4))
                                      for st, _, ls in strategies]),
                [name for _, name, _ in strategies], loc="lower right")
    fig.suptitle("Optimal thrust program against constant q and constant mass flow")
    return fig


# ---------------------------------------------------------------------------------------------


def fig6_us1976(ctx):
    """Optimum apogee against mass ratio, the paper's constant air (a) against the U.S. Standard
    Atmosphere 1976 with inverse-square gravity (b, configs/us1976.json), both simple strategies
    and the optimal program."""
    us1976 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "configs", "us1976.json")
    sets = list(ctx.sets) or ["vehicle.mass_ratio=2:10:1"]

    def optimum(spec):
        cmd = [ctx.binary, "optimize", "--quiet", "--format", "json"]
        for item in sets:
            cmd += ["--set", item]
        if spec:
            cmd.append(spec)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"apogee failed ({proc.returncode}): {proc.stderr.strip()}")
        return json.loads(proc.stdout)["cases"]

    fig, axes = plt.subplots(1, 2, figsize=WIDE)
    panels = [(axes[0], ctx.spec, "(a) the paper's model: constant air and gravity"),
              (axes[1], us1976, "(b) U.S. 1976 atmosphere, inverse-square gravity")]
    lines = [("constant_q", "constant q", "-", "o"), ("constant_mdot", "constant mass flow", "--", "s"),
             ("optimal", "optimal program", "-", "^")]
    for ax, spec, title in panels:
        cases = optimum(spec)
        r = [c["derived"]["mass_ratio"] for c in cases]
        for i, (key, name, ls, marker) in enumerate(lines):
            h = [num(c[key]["apogee_m"]) * 1e-3 if key in c else float("nan") for c in cases]
            ax.plot(r, h, color=colour(i), linestyle=ls, marker=marker, markersize=4, label=name)
        ax.set_xlabel("Mass ratio r = m_o / m_r (-)")
        ax.set_ylabel("Optimum apogee (km)")
        ax.set_title(title)
        ax.set_ylim(bottom=0)
    axes[0].legend(loc="upper left")
    fig.suptitle("Optimum apogee against mass ratio: the paper's model and real air")
    return fig


def us1976_supported(ctx):
    us1976 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "configs", "us1976.json")
    return None if os.path.exists(us1976) else "configs/us1976.json is missing"


def fig7_dispersion(ctx):
    """The apogee's dispersion on the paper's case at r = 6 (docs/reference/dispersion.md):
    Cd ~ N(0.9, 0.05^2), dry mass ~ U(190, 210) kg, 10,000 samples, each strategy's burn fixed at
    its nominal optimum; histograms with the 1, 5, 10, 50, 90, 95 and 99th percentiles (the
    summary's) and the nominal apogee marked."""
    import csv
    import tempfile
    with tempfile.TemporaryDirectory() as work:
        samples = os.path.join(work, "samples.csv")
        cmd = [ctx.binary, "dispersion", "--set", "vehicle.mass_ratio=6",
               "--vary", "vehicle.drag_coefficient=normal:0.9:0.05",
               "--vary", "vehicle.dry_mass_kg=uniform:190:210", "--samples", "10000",
               "--seed", "1", "--samples-out", samples]  # its own case: --set and --spec sweep
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"apogee failed ({proc.returncode}): {proc.stderr.strip()}")
        summary = {s["strategy"]: s for s in json.loads(proc.stdout)["strategies"]}
        with open(samples) as f:
            rows = list(csv.DictReader(f))
    fig, axes = plt.subplots(1, 2, figsize=WIDE)
    for i, (ax, (key, name)) in enumerate(zip(axes, [("constant_q", "constant q"),
                                                     ("constant_mdot", "constant mass flow")])):
        h = [float(r[f"{key}_apogee_m"]) * 1e-3 for r in rows if r[f"{key}_apogee_m"]]
        ax.hist(h, bins=48, color=colour(i), alpha=0.75)
        stats = summary[key]["apogee_m"]
        for j, p in enumerate(("p1", "p5", "p10", "p50", "p90", "p95", "p99")):
            ax.axvline(stats[p] * 1e-3, color="black", linewidth=0.8, linestyle=":")
            # Two rows of labels: neighbouring percentiles (P1, P5) do not overlap.
            ax.annotate(p.upper(), (stats[p] * 1e-3, 1.0 + 0.07 * (j % 2)),
                        xycoords=("data", "axes fraction"), ha="center", va="bottom", fontsize=8)
        ax.axvline(summary[key]["nominal_apogee_m"] * 1e-3, **OPTIMUM_STYLE)
        ax.set_xlabel("Apogee (km)")
        ax.set_ylabel("Samples")
        ax.set_title(f"{name}: mean {stats['mean'] * 1e-3:.2f} km, SD {stats['sd'] * 1e-3:.2f} km",
                     pad=24)
    fig.suptitle("Apogee dispersion, r = 6: Cd ~ N(0.9, 0.05^2), dry mass ~ U(190, 210) kg "
                 "(dashed: nominal)", y=0.99)
    fig.subplots_adjust(top=0.76, wspace=0.25)
    return fig


def dispersion_supported(ctx):
    proc = subprocess.run([ctx.binary, "dispersion", "--help"], capture_output=True, text=True)
    return None if proc.returncode == 0 else "this apogee has no dispersion subcommand"


@dataclass
class Figure:
    name: str
    draw: Callable[[Context], "plt.Figure"]
    supported: Callable[[Context], Optional[str]] = lambda ctx: None


FIGURES = [
    Figure("fig1_constant_q_burn", fig1_constant_q_burn),
    Figure("fig2_constant_q_phi", fig2_constant_q_phi),
    Figure("fig3_constant_mdot_burn", fig3_constant_mdot_burn),
    Figure("fig4_constant_mdot_phi", fig4_constant_mdot_phi),
    Figure("fig5_goddard_vs_simple", fig5_goddard_vs_simple, strategy_supported("optimal")),
    Figure("fig6_us1976", fig6_us1976, us1976_supported),
    Figure("fig7_dispersion", fig7_dispersion, dispersion_supported),
]


def save(fig, out_dir, name, svg):
    written = []
    path = os.path.join(out_dir, name + ".png")
    fig.savefig(path, format="png", metadata=PNG_METADATA)
    written.append(path)
    if svg:
        path = os.path.join(out_dir, name + ".svg")
        fig.savefig(path, format="svg", metadata=SVG_METADATA)
        written.append(path)
    plt.close(fig)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Draw the figures of Lee (2012) (and later ones) from the apogee CLI.")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "figures"),
                        help="output directory (default: docs/figures of the repository)")
    parser.add_argument("--svg", action="store_true", help="also write SVG beside each PNG")
    parser.add_argument("--spec", default=None,
                        help="rocket spec JSON passed to apogee (default: the embedded paper spec)")
    parser.add_argument("--apogee", default=os.path.join(ROOT, "build", "apogee"),
                        help="the apogee binary (default: build/apogee of the repository)")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="PATH=VALUE",
                        help="forwarded to apogee as --set PATH=VALUE (repeatable), e.g. "
                             "vehicle.mass_ratio=4,6")
    parser.add_argument("--phi", default="-50:50:1",
                        help="phi range of figures 2 and 4, FROM:TO:STEP in percent; write --phi=-30:30:5 "
                             "for a negative FROM (default -50:50:1)")
    parser.add_argument("--only", action="append", default=[], metavar="NAME",
                        help="draw only this figure (repeatable), e.g. fig2_constant_q_phi")
    args = parser.parse_args(argv)

    binary = os.path.abspath(args.apogee)
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        print(f"plot_figures.py: no apogee binary at {binary} (build it, or pass --apogee)",
              file=sys.stderr)
        return 2
    parse_phi(args.phi)
    known = {f.name for f in FIGURES}
    for name in args.only:
        if name not in known:
            print(f"plot_figures.py: unknown figure {name} (known: {', '.join(sorted(known))})",
                  file=sys.stderr)
            return 2

    apply_style()
    os.makedirs(args.out, exist_ok=True)
    ctx = Context(binary=binary, spec=args.spec, sets=args.sets, phi=args.phi)
    failed = 0
    for figure in FIGURES:
        if args.only and figure.name not in args.only:
            continue
        reason = figure.supported(ctx)
        if reason:
            print(f"skipped {figure.name}: {reason}")
            continue
        try:
            fig = figure.draw(ctx)
        except ApogeeError as e:
            print(f"plot_figures.py: {figure.name}: {e}", file=sys.stderr)
            plt.close("all")
            failed += 1
            continue
        for path in save(fig, args.out, figure.name, args.svg):
            print(f"wrote {path}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
