"""scripts/plot's command line: reads the outputs, checks they make one picture, draws it with
the module of their kind and writes it. A user's error (a file that cannot be read or drawn, a
bad option) is one line naming the file, exit 2; never a traceback."""

import argparse
import importlib
import sys

from .errors import InputError
from .output import default_output, picture_format
from .read import read_output
from .spec import load_spec_file

USAGE = """Draws any output of apogee: optimize (the apogee against the swept leaves), simulate
(the flight against time; --summary: the burn and coast altitudes), curve (the apogee against phi,
the paper's Figs. 2 and 4), dispersion (histograms of the apogee from the summary and/or the
samples file) and size (the sized values), from CSV, JSON or JSON Lines, `-` for standard input.
Several files of one kind are overlaid (a dispersion summary goes with its samples file)."""

# The module and function that draw each kind; imported once the inputs are read (matplotlib
# takes a second to load: a bad input is told at once).
DRAW = {"optimize": ("optimize", "draw"), "simulate": ("simulate", "draw"),
        "simulate-summary": ("bars", "summary"), "curve": ("curve", "draw"),
        "dispersion": ("dispersion", "draw"), "dispersion-samples": ("dispersion", "draw"),
        "size": ("bars", "size")}


def parser():
    p = argparse.ArgumentParser(prog="plot", description=USAGE,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="apogee outputs; - reads standard input")
    p.add_argument("-o", "--output", metavar="OUT.png|OUT.svg",
                   help="the picture to write (default: the first FILE's name with .png, here)")
    p.add_argument("--spec", metavar="SPEC.json",
                   help="the spec the outputs came from: the title (its description), the "
                        "limits and the motor for CSV, which has no meta (it replaces a JSON "
                        "output's meta.resolved_spec)")
    p.add_argument("--strategy", metavar="NAME[,NAME...]",
                   help="draw only these strategies (e.g. constant-q,optimal)")
    p.add_argument("--title", help="the title (default: the spec's description)")
    return p


def only(outputs, wanted):
    """The outputs with only the strategies asked for."""
    names = {w.strip().replace("-", "_") for w in wanted.split(",") if w.strip()}
    for o in outputs:
        present = list(dict.fromkeys(i.strategy for i in o.items if i.strategy))
        o.items = [i for i in o.items if i.strategy in names or i.strategy is None]
        if not any(i.strategy in names for i in o.items):
            raise InputError(f"{o.name}: no strategy {wanted} in it "
                             f"(it has {', '.join(present) or 'none'})")
    return outputs


def kind_of(outputs):
    kinds = list(dict.fromkeys(o.kind for o in outputs))
    if len(kinds) > 1 and set(kinds) != {"dispersion", "dispersion-samples"}:
        described = ", ".join(f"{o.name} is {o.kind}" for o in outputs)
        raise InputError("one picture needs outputs of one kind (a dispersion summary may go "
                         f"with its samples): {described}")
    return kinds[0]


class MissingMatplotlib(Exception):
    pass


def drawing(module):
    """apogee_plot.style and the module that draws the kind (matplotlib loads here)."""
    try:
        return (importlib.import_module(".style", __package__),
                importlib.import_module(f".{module}", __package__))
    except ModuleNotFoundError as e:
        if (e.name or "").split(".")[0] == "matplotlib":
            raise MissingMatplotlib() from None
        raise


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        if args.files.count("-") > 1:
            raise InputError("- (standard input) can be read once")
        out = args.output or default_output(args.files[0])
        picture_format(out)
        spec = load_spec_file(args.spec) if args.spec else None
        outputs = [read_output(path, spec) for path in args.files]
        if args.strategy:
            outputs = only(outputs, args.strategy)
        module, function = DRAW[kind_of(outputs)]
        style, draw = drawing(module)
        style.apply_style()
        style.save(getattr(draw, function)(outputs, args), out)
    except InputError as e:
        print(f"plot: {e}", file=sys.stderr)
        return 2
    except MissingMatplotlib:
        print("plot: needs matplotlib: use Debian's /usr/bin/python3 with python3-matplotlib "
              "(scripts/setup --with-plots installs it)", file=sys.stderr)
        return 1
    print(f"wrote {out}")
    return 0
