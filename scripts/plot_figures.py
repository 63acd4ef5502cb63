#!/usr/bin/python3
"""Draws the figures of Lee (2012), and those beyond the paper, from the apogee command-line tool.

    /usr/bin/python3 scripts/plot_figures.py [--out DIR] [--svg] [--spec FILE]
                                             [--apogee PATH] [--set PATH=VALUE ...]
                                             [--phi=FROM:TO:STEP] [--samples N] [--only NAME ...]

Use Debian's Python (/usr/bin/python3, package python3-matplotlib; `scripts/setup --with-plots`
installs it); `scripts/figures` is the one command that builds apogee and regenerates every figure.
The pictures are drawn by scripts/apogee_plot, the code of scripts/plot: each figure runs the
binary, reads its output as scripts/plot reads a file and draws it with the same functions.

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
                           mass flow; drawn once `apogee simulate --help` offers an `optimal`
                           strategy
  fig6_us1976              optimum apogee against mass ratio, the paper's air and U.S. 1976
  fig7_dispersion          histograms of the apogee at r = 6 with the percentiles marked

To add a figure: write `def figN_name(ctx): ...` returning a matplotlib Figure (ctx.output(...)
runs the binary with the common arguments and returns its output as apogee_plot.read gives it),
and append Figure("figN_name", figN_name, supported=<probe>) to FIGURES. Probes receive ctx and
return None when the figure can be drawn, or the reason it cannot.

Output is deterministic: Agg backend, a fixed style (apogee_plot.style, independent of any
matplotlibrc), fixed size and DPI, no Software/Date metadata, fixed SVG hash salt.
"""

import argparse
import math
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Callable, Dict, List, Optional

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from apogee_plot import curve, dispersion, optimize, simulate, style  # noqa: E402
from apogee_plot.errors import InputError  # noqa: E402
from apogee_plot.read import parse, read_output  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402  (after apogee_plot, which picks the Agg backend)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
US1976 = os.path.join(ROOT, "configs", "us1976.json")


class ApogeeError(RuntimeError):
    pass


@dataclass
class Context:
    binary: str
    spec: Optional[str]
    sets: List[str]
    phi: str
    samples: int = 10000
    _cache: Dict[tuple, object] = field(default_factory=dict)

    def run(self, *args, sets=None, spec=None):
        """Runs `apogee ARGS [--set ...] [spec]` (the common --set and --spec unless given)."""
        cmd = [self.binary, *args]
        for s in self.sets if sets is None else sets:
            cmd += ["--set", s]
        spec = self.spec if spec is None else spec
        if spec:
            cmd.append(spec)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise ApogeeError(f"{' '.join(cmd)} failed (exit {proc.returncode}): "
                              f"{proc.stderr.strip()}")
        return proc

    def output(self, *args, sets=None, spec=None):
        """`apogee ARGS --format json ...` read as scripts/plot reads a file (cached)."""
        key = (args, None if sets is None else tuple(sets), spec)
        if key not in self._cache:
            proc = self.run(*args, "--format", "json", sets=sets, spec=spec)
            try:
                self._cache[key] = parse(proc.stdout, f"apogee {' '.join(args)}")
            except InputError as e:
                raise ApogeeError(f"apogee {' '.join(args)}: {e}") from None
        return self._cache[key]

    def help_text(self, *subcommand):
        key = ("help",) + subcommand
        if key not in self._cache:
            proc = subprocess.run([self.binary, *subcommand, "--help"], capture_output=True,
                                  text=True)
            self._cache[key] = proc.stdout + proc.stderr
        return self._cache[key]


def parse_phi(spec):
    lo, hi, step = (float(x) for x in spec.split(":"))
    if step <= 0 or hi < lo:
        raise SystemExit(f"plot_figures.py: bad --phi {spec} (FROM:TO:STEP, FROM <= TO, STEP > 0)")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    return [round(lo + i * step, 10) for i in range(count)]


def titled(text):
    return SimpleNamespace(title=text)


# ---------------------------------------------------------------------------------------------
# The paper's figures


def burn_figure(ctx, strategy, model_key, model_name, title):
    """Velocity and altitude during the burn: the model's solution (an extra column of the
    paper's model) as lines, the implicit scheme as markers; a colour per case."""
    flights = ctx.output("simulate", "--strategy", strategy)
    fig = simulate.figure([flights], panels=("v", "h"), title=title, burn_only=True,
                          model=model_key, model_names=(model_name, "implicit scheme (Eq. 17)"),
                          marks=False, limits=False, panel_size=(5.0, 4.2))
    headings = ("(a) velocity during the burn", "(b) altitude during the burn")
    for ax, heading in zip(fig.axes, headings):
        ax.set_title(heading)
        ax.set_ylim(bottom=0)
    return fig


def fig1_constant_q_burn(ctx):
    return burn_figure(ctx, "constant-q", "closed_form", "closed form (Eqs. 5-9)",
                       "Fig. 1  Constant q: burn at each case's optimum")


def fig3_constant_mdot_burn(ctx):
    return burn_figure(ctx, "constant-mdot", "approximate", "approximate (Eqs. 10-13)",
                       "Fig. 3  Constant mass flow: burn at each case's optimum")


def fig2_constant_q_phi(ctx):
    return curve.draw([ctx.output("curve", "--strategy", "constant-q", "--phi", ctx.phi)],
                      titled("Fig. 2  Constant q"))


def fig4_constant_mdot_phi(ctx):
    return curve.draw([ctx.output("curve", "--strategy", "constant-mdot", "--phi", ctx.phi)],
                      titled("Fig. 4  Constant mass flow"))


# ---------------------------------------------------------------------------------------------
# Beyond the paper (drawn when the binary supports them)


def strategy_supported(name):
    def probe(ctx):
        text = ctx.help_text("simulate")
        return None if name in text else f"`apogee simulate --help` offers no '{name}' strategy yet"
    return probe


def fig5_goddard_vs_simple(ctx):
    """The optimal (Goddard) program against the paper's two simple strategies, each at its own
    optimum, over the whole flight (burn and coast): a colour per case, a line style per
    strategy."""
    flights = [ctx.output("simulate", "--strategy", s)
               for s in ("constant-q", "constant-mdot", "optimal")]
    fig = simulate.figure(flights, panels=("v", "h"), marks=False, panel_size=(5.0, 4.2),
                          title="Optimal thrust program against constant q and constant mass flow")
    for ax, heading in zip(fig.axes, ("(a) velocity", "(b) altitude, burn and coast")):
        ax.set_title(heading)
        ax.set_ylim(bottom=0)
    return fig


def fig6_us1976(ctx):
    """Optimum apogee against mass ratio, the paper's constant air (a) against the U.S. Standard
    Atmosphere 1976 with inverse-square gravity (b, configs/us1976.json), both simple strategies
    and the optimal program."""
    sets = list(ctx.sets) or ["vehicle.mass_ratio=2:10:1"]
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.4))
    panels = [(axes[0], ctx.spec or "", "(a) the paper's model: constant air and gravity"),
              (axes[1], US1976, "(b) U.S. 1976 atmosphere, inverse-square gravity")]
    for ax, spec, heading in panels:
        out = ctx.output("optimize", "--quiet", sets=sets, spec=spec)
        if len(out.swept) == 1:
            optimize.sweep_axes(ax, [out], out.swept[0])
            optimize.from_zero(ax)
        else:
            optimize.bars(ax, [out])
        ax.set_title(heading)
    style.title(fig, "Optimum apogee against mass ratio: the paper's model and real air")
    fig.tight_layout()
    return fig


def us1976_supported(ctx):
    return None if os.path.exists(US1976) else "configs/us1976.json is missing"


def fig7_dispersion(ctx):
    """The apogee's dispersion on the paper's case at r = 6 (docs/reference/dispersion.md):
    Cd ~ N(0.9, 0.05^2), dry mass ~ U(190, 210) kg, 10,000 samples (--samples), each strategy's
    burn fixed at its nominal optimum; histograms with the 1, 5, 10, 50, 90, 95 and 99th
    percentiles (the summary's) and the nominal apogee marked; its own case (--set and --spec
    are not used)."""
    with tempfile.TemporaryDirectory() as work:
        samples_path = os.path.join(work, "samples.csv")
        summary = ctx.output("dispersion", "--vary", "vehicle.drag_coefficient=normal:0.9:0.05",
                             "--vary", "vehicle.dry_mass_kg=uniform:190:210",
                             "--samples", str(ctx.samples),
                             "--seed", "1", "--samples-out", samples_path,
                             sets=["vehicle.mass_ratio=6"], spec="")
        try:
            samples = read_output(samples_path)
        except InputError as e:
            raise ApogeeError(f"apogee dispersion --samples-out: {e}") from None
    for out in (summary, samples):
        out.items = [i for i in out.items if i.strategy in ("constant_q", "constant_mdot")]
    return dispersion.draw([summary, samples], titled("The paper's case at mass ratio r = 6"))


def dispersion_supported(ctx):
    proc = subprocess.run([ctx.binary, "dispersion", "--help"], capture_output=True, text=True)
    return None if proc.returncode == 0 else "this apogee has no dispersion subcommand"


@dataclass
class Figure:
    name: str
    draw: Callable[[Context], object]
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
    """The figure as PNG (and SVG), each written atomically; closes it."""
    paths = [os.path.join(out_dir, name + ext) for ext in ([".png", ".svg"] if svg else [".png"])]
    for path in paths:
        style.save(fig, path, close=path == paths[-1])
    return paths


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
                        help="phi range of figures 2 and 4, FROM:TO:STEP in percent; write "
                             "--phi=-30:30:5 for a negative FROM (default -50:50:1)")
    parser.add_argument("--samples", type=int, default=10000, metavar="N",
                        help="samples of the dispersion of fig7 (default 10000)")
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

    style.apply_style()
    os.makedirs(args.out, exist_ok=True)
    if args.samples < 2:
        print(f"plot_figures.py: --samples {args.samples}: needs at least 2", file=sys.stderr)
        return 2
    ctx = Context(binary=binary, spec=args.spec, sets=args.sets, phi=args.phi, samples=args.samples)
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
            paths = save(fig, args.out, figure.name, args.svg)
        except (ApogeeError, InputError) as e:
            print(f"plot_figures.py: {figure.name}: {e}", file=sys.stderr)
            plt.close("all")
            failed += 1
            continue
        for path in paths:
            print(f"wrote {path}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
