"""optimize: each strategy's optimum apogee against the swept leaf (a line per strategy), against
two swept leaves (a panel per strategy, a line per value of the second leaf), or, without a
sweep, a bar per strategy. A strategy that failed or is infeasible at a point leaves a gap in its
line there, an x on the axis below it, and the count in its legend entry."""

import math

import matplotlib.pyplot as plt
from matplotlib.transforms import blended_transform_factory

from . import names, style
from .bars import failure, horizontal
from .errors import InputError

APOGEE_LABEL = "Apogee above the launch site (km)"


def flew(point):
    return point.status == "ok" and not math.isnan(point.apogee_m)


def positions(values):
    """x of each swept value: the value itself, or its rank when the values are text."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return {v: v for v in values}, None
    order = list(dict.fromkeys(values))
    return {v: i for i, v in enumerate(order)}, order


def strategy_label(points, strategy):
    label = names.strategy_name(strategy)
    motors = {p.motor for p in points if p.motor}
    if strategy and strategy.startswith("thrust_curve") and len(motors) == 1:
        label += f", {motors.pop()}"
    return label


def failure_note(points):
    bad = [p for p in points if not flew(p)]
    if not bad:
        return ""
    kinds = " or ".join(sorted({p.status if p.status != "ok" else "no apogee" for p in bad}))
    return f" ({kinds} at {len(bad)} of {len(points)} points: gaps, x)"


def draw_line(ax, points, x_of, colour, linestyle, label):
    """The apogee at each point, sorted by x (x_of: a point's x); a gap and an x on the axis
    where it did not fly."""
    points = sorted(points, key=x_of)
    x = [x_of(p) for p in points]
    y = [p.apogee_m * 1e-3 if flew(p) else math.nan for p in points]
    ax.plot(x, y, color=colour, linestyle=linestyle, marker="o", markersize=3.5,
            label=label + failure_note(points))
    bad = [x_of(p) for p in points if not flew(p)]
    if bad:
        ax.plot(bad, [0.0] * len(bad), linestyle="none", marker="x", markersize=7, color=colour,
                clip_on=False, transform=blended_transform_factory(ax.transData, ax.transAxes))


def with_whole_case_failures(points):
    """A case that failed as a whole (no strategy in it) is a failed point of every strategy."""
    strategies = list(dict.fromkeys(p.strategy for p in points if p.strategy))
    out = [p for p in points if p.strategy]
    for p in points:
        if not p.strategy:
            out += [type(p)(**dict(vars(p), strategy=s)) for s in strategies]
    return out


def swept_leaves(outputs):
    swept = outputs[0].swept
    for o in outputs[1:]:
        if o.swept != swept:
            raise InputError(f"{o.name} sweeps {', '.join(o.swept) or 'nothing'} and "
                             f"{outputs[0].name} {', '.join(swept) or 'nothing'}: overlaid "
                             "optimize outputs must sweep the same leaves")
    if len(swept) > 2:
        raise InputError(f"{outputs[0].name}: {len(swept)} swept leaves ({', '.join(swept)}); the "
                         "apogee is drawn against one or two: pin the others with --set PATH=VALUE")
    return swept


def file_suffix(outputs, output):
    return f" — {output.name}" if len(outputs) > 1 else ""


def sweep_axes(ax, outputs, x_leaf, strategy=None, second=None, first_colour=0):
    """The lines of one panel: a line per (file, strategy) or, given the second leaf, a line per
    (file, value of the second leaf) of one strategy."""
    groups = {}
    for o in outputs:
        for p in with_whole_case_failures(o.items):
            if strategy is not None and p.strategy != strategy:
                continue
            key = (o.name, p.params.get(second) if second else p.strategy)
            groups.setdefault(key, (o, []))[1].append(p)
    place, categories = positions([p.params.get(x_leaf) for _, pts in groups.values() for p in pts])
    for i, ((_, key), (o, pts)) in enumerate(groups.items()):
        label = names.leaf_value(second, key) if second else strategy_label(pts, key)
        draw_line(ax, pts, lambda p: place[p.params.get(x_leaf)], style.colour(first_colour + i),
                  "-", label + file_suffix(outputs, o))
    if categories:
        ax.set_xticks(range(len(categories)), [names.number(c) for c in categories])
    ax.set_xlabel(names.leaf_axis_label(x_leaf))
    ax.set_ylabel(APOGEE_LABEL)
    ax.legend(fontsize=8)


def from_zero(ax):
    """The apogee axis from 0 to above every line (of every panel that shares it)."""
    ax.autoscale(axis="y")
    ax.set_ylim(bottom=0)


def bars(ax, outputs):
    """Without a sweep: a bar per (file, strategy); a failed one says so in place of its bar."""
    entries = [(p, o) for o in outputs for p in with_whole_case_failures(o.items)]
    horizontal(ax, [(strategy_label([p], p.strategy) + file_suffix(outputs, o),
                     [(p.apogee_m * 1e-3, style.colour(i))] if flew(p) else [],
                     f"{p.apogee_m * 1e-3:.3f} km" if flew(p) else failure(p))
                    for i, (p, o) in enumerate(entries)])
    ax.set_xlabel(APOGEE_LABEL)


def draw(outputs, options):
    swept = swept_leaves(outputs)
    title = options.title if options.title is not None else names.title_of(outputs)
    if not swept:
        fig, ax = plt.subplots(figsize=(7.0, 1.2 + 0.45 * sum(len(o.items) for o in outputs)))
        bars(ax, outputs)
    elif len(swept) == 1:
        fig, ax = plt.subplots(figsize=(7.0, 4.6))
        sweep_axes(ax, outputs, swept[0])
        from_zero(ax)
    else:
        strategies = list(dict.fromkeys(p.strategy for o in outputs for p in o.items if p.strategy))
        columns = min(len(strategies), 3) or 1
        rows = math.ceil(len(strategies) / columns) or 1
        fig, axes = plt.subplots(rows, columns, figsize=(5.2 * columns, 4.2 * rows), squeeze=False,
                                 sharey=True)
        for ax, strategy in zip(axes.flat, strategies):
            sweep_axes(ax, outputs, swept[0], strategy, swept[1])
            points = [p for o in outputs for p in o.items if p.strategy == strategy]
            ax.set_title(strategy_label(points, strategy))
        for ax in list(axes.flat)[len(strategies):]:
            ax.set_visible(False)
        from_zero(axes.flat[0])
    style.title(fig, title)
    fig.tight_layout()
    return fig
