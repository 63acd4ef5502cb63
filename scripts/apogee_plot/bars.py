"""Bar pictures of the outputs with one number a row: simulate --summary (each solution's apogee
as the altitude at burnout plus the coast's gain), size (each strategy's value of the sized leaf)
and an optimize run without a sweep (each strategy's apogee). A failed row says so in place of
its bar."""

import math

import matplotlib.pyplot as plt
from matplotlib.patches import Patch

from . import names, style


def horizontal(ax, rows):
    """rows: (label, [(length, colour), ...] stacked, note at the bar's end); no bars: failed."""
    for i, (_, segments, note) in enumerate(rows):
        left = 0.0
        for length, colour in segments:
            ax.barh(i, length, left=left, color=colour)
            left += length
        ax.annotate(f" {note}", (left, i), va="center", fontsize=8)
    ax.set_yticks(range(len(rows)), [label for label, _, _ in rows])
    ax.invert_yaxis()
    ax.margins(x=0.25)


def failure(row):
    return f"{row.status}: {names.shorten(row.error, 60)}"


def figure(rows):
    fig, ax = plt.subplots(figsize=(8.0, 1.4 + 0.4 * len(rows)))
    horizontal(ax, rows)
    return fig, ax


def summary(outputs, options):
    rows = []
    for o in outputs:
        for s in o.items:
            parts = [names.strategy_name(s.strategy), s.solution.replace("_", " "),
                     names.case_label(s.params), o.name if len(outputs) > 1 else ""]
            burnout = s.values.get("burnout_altitude_m", math.nan) * 1e-3
            coast = s.values.get("coast_altitude_m", math.nan) * 1e-3
            flew = s.status == "ok" and math.isfinite(burnout + coast)
            rows.append((", ".join(p for p in parts if p),
                         [(burnout, style.colour(0)), (coast, style.colour(2))] if flew else [],
                         f"apogee {burnout + coast:.3f} km" if flew else failure(s)))
    fig, ax = figure(rows)
    ax.set_xlabel("Altitude above the launch site (km)")
    style.title(fig, options.title if options.title is not None else names.title_of(outputs))
    fig.tight_layout()
    style.legend_below(fig, [Patch(color=style.colour(0)), Patch(color=style.colour(2))],
                       ["burn: altitude at burnout", "coast: altitude gained after burnout"])
    return fig


def size(outputs, options):
    leaves = list(dict.fromkeys(s.solve_for for o in outputs for s in o.items))
    targets = list(dict.fromkeys(names.number(s.target_apogee_m * 1e-3)
                                 for o in outputs for s in o.items))
    unit = names.split_unit(leaves[0])[1] if len(leaves) == 1 else ""
    rows = []
    for o in outputs:
        for i, s in enumerate(o.items):
            flew = s.status == "ok" and math.isfinite(s.value)
            label = names.strategy_name(s.strategy) + (f" — {o.name}" if len(outputs) > 1 else "")
            rows.append((label,
                         [(s.value, style.colour(len(rows)))] if flew else [],
                         f"{names.number(s.value)} {unit}" if flew else failure(s)))
    fig, ax = figure(rows)
    ax.set_xlabel(names.leaf_axis_label(leaves[0]) if len(leaves) == 1 else
                  "Value of the sized leaf")
    ax.set_title(f"The value at which each strategy's optimum reaches {' / '.join(targets)} km")
    style.title(fig, options.title if options.title is not None else names.title_of(outputs))
    fig.tight_layout()
    return fig
