"""One look for every picture (independent of any matplotlibrc) and the save: deterministic
bytes (Agg, fixed style, size and DPI, no dates or software in the metadata, a fixed SVG hash
salt), SVG text kept as text (searchable), PNG in 256 colours (a third of the size, the same to
the eye: the pictures have few colours), written atomically (a temporary file renamed)."""

import io
import os
import tempfile
import textwrap

import matplotlib
from PIL import Image  # matplotlib's own dependency (Debian python3-pil)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from .errors import InputError  # noqa: E402
from .output import picture_format  # noqa: E402

DPI = 150
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
           "#17becf", "#bcbd22", "#7f7f7f"]
LINESTYLES = ["-", (0, (6, 3)), (0, (1.5, 1.5)), (0, (6, 2, 1.5, 2)), (0, (3, 1, 1, 1, 1, 1))]
LIMIT_STYLE = dict(color="black", linestyle=(0, (4, 2)), linewidth=1.0)
OPTIMUM_STYLE = dict(color="black", linestyle=(0, (6, 3)), linewidth=1.0)
APPROXIMATE_STYLE = dict(linestyle=(0, (2.5, 1.5)), linewidth=1.3)
METADATA = {"png": {"Software": None},
            "svg": {"Date": None, "Creator": None, "Format": None, "Type": None}}


def apply_style():
    matplotlib.rcdefaults()
    matplotlib.rcParams.update({
        "font.family": "DejaVu Sans",
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "axes.grid": True,
        "grid.color": "0.85",
        "grid.linewidth": 0.6,
        "axes.prop_cycle": matplotlib.cycler(color=COLOURS),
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
        "svg.fonttype": "none",   # text as <text>, so that tests and users can search it
        "path.simplify": False,
    })


def colour(i):
    return COLOURS[i % len(COLOURS)]


def linestyle(i):
    return LINESTYLES[i % len(LINESTYLES)]


def handle(**style):
    """A legend entry's line without data."""
    return Line2D([], [], **style)


def title(fig, text, y=None):
    """The picture's title (the spec's description), wrapped."""
    if text:
        kwargs = {} if y is None else {"y": y}
        lines = [wrapped for line in text.split("\n")
                 for wrapped in textwrap.wrap(line, 100, break_on_hyphens=False)]
        fig.suptitle("\n".join(lines), **kwargs)


def legend_below(fig, handles, labels, columns=None):
    """One legend for the whole picture, under its panels."""
    if handles:
        columns = columns or min(len(labels), 3)
        fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=columns,
                   frameon=False)


def write_png(fig, f):
    """The figure as a 256-colour PNG (median cut, no dithering: deterministic)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", metadata=METADATA["png"])
    buffer.seek(0)
    # Pillow >= 9.1 names its constants in enums, older ones on Image.
    method = getattr(Image, "Quantize", Image).MEDIANCUT
    dither = getattr(Image, "Dither", Image).NONE
    image = Image.open(buffer).convert("RGB").quantize(256, method=method, dither=dither)
    image.save(f, format="PNG", optimize=True, dpi=(DPI, DPI))


def save(fig, path, close=True):
    """Writes fig to path (.png or .svg by its name), atomically; closes it unless told not to."""
    try:
        fmt = picture_format(path)
    except InputError:
        plt.close(fig)
        raise
    directory = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix=".plot-", suffix="." + fmt, dir=directory)
    except OSError as e:
        plt.close(fig)
        raise InputError(f"-o {path}: cannot write there ({e.strerror})") from None
    try:
        with os.fdopen(fd, "wb") as f:
            if fmt == "png":
                write_png(fig, f)
            else:
                fig.savefig(f, format=fmt, metadata=METADATA[fmt])
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except OSError as e:
        raise InputError(f"-o {path}: cannot write it ({e.strerror})") from None
    finally:
        if close:
            plt.close(fig)
        if os.path.exists(tmp):
            os.unlink(tmp)
