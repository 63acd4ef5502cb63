"""simulate: flights against time. Altitude, velocity, sensed acceleration in g, Mach number,
dynamic pressure and thrust, one panel each (a flight in the launch plane adds its angle of
attack and its trajectory, altitude against the distance downrange); burnout, max-q and apogee
marked on every curve;
the spec's limits as dashed lines; several flights (strategies, cases, files) overlaid, named by
strategy, motor and time scale, and by their swept values (a colour per case and a line style per
strategy when both vary)."""

import math
from dataclasses import dataclass
from typing import Optional

import matplotlib.pyplot as plt

from . import fields, names, style
from .overlay import arrange
from .spec import STANDARD_GRAVITY_M_S2


@dataclass
class Quantity:
    column: str
    label: str
    scale: float
    limit: Optional[str] = None   # the spec leaf that bounds it


QUANTITIES = {
    "h": Quantity("h_m", "Altitude h (km)", 1e-3),
    "v": Quantity("v_m_s", "Velocity v (m/s)", 1.0),
    "a": Quantity("a_m_s2", "Acceleration (T − D)/m (g)", 1 / STANDARD_GRAVITY_M_S2,
                  "vehicle.max_acceleration_g"),
    "mach": Quantity("mach", "Mach number M (-)", 1.0),
    "q": Quantity("dynamic_pressure_Pa", "Dynamic pressure q (kPa)", 1e-3,
                  "vehicle.max_dynamic_pressure_Pa"),
    "thrust": Quantity("thrust_N", "Thrust T (kN)", 1e-3, "engine.max_thrust_to_weight"),
    "aoa": Quantity(fields.PLANE_SERIES[1], "Angle of attack (deg)", 1.0),
}
PANELS = ("h", "v", "a", "mach", "q", "thrust")
EVENTS = {"burnout": ("o", 8), "max-q": ("s", 5), "apogee": ("^", 6)}  # marker, size: a big o
# around the square where max-q is at burnout
TIME_LABEL = "Time t (s)"


def rows(flight, burn_only):
    phase = flight.series.get("phase") or []
    n = len(flight.series.get("t_s", []))
    if not burn_only or not phase:
        return list(range(n))
    return [i for i in range(n) if phase[i] not in ("pad", "coast")]


def argmax(values):
    best = None
    for i, v in enumerate(values):
        if not math.isnan(v) and (best is None or v > values[best]):
            best = i
    return best


def events(flight):
    """Row of each event: burnout (the last row before the coast), max-q and apogee."""
    s = flight.series
    phase = s.get("phase") or []
    found = {}
    coast = [i for i, p in enumerate(phase) if p == "coast"]
    if coast and coast[0] > 0:
        found["burnout"] = coast[0] - 1
    for name, column in (("max-q", "dynamic_pressure_Pa"), ("apogee", "h_m")):
        if column in s and argmax(s[column]) is not None:
            found[name] = argmax(s[column])
    return found


def limit_value(quantity, d):
    """The limit of the flight's case in the panel's unit, or None."""
    if not quantity.limit:
        return None
    value = d.output.spec.value(quantity.limit, d.item.params)
    if value is None:
        return None
    if quantity.limit == "engine.max_thrust_to_weight":
        mass = d.item.series.get("mass_kg") or [math.nan]
        value *= mass[0] * d.output.spec.launch_gravity(d.item.params)
        return None if math.isnan(value) else value * quantity.scale
    return value * (1.0 if quantity.limit.endswith("_g") else quantity.scale)


def draw_limits(ax, quantity, drawn):
    values = {}
    for d in drawn:
        v = limit_value(quantity, d)
        if v is not None:
            values.setdefault(v, []).append(d)
    for v, ds in values.items():
        kw = dict(style.LIMIT_STYLE, color=ds[0].colour if len(values) > 1 else "black")
        ax.axhline(v, **kw)
        leaf_value = ds[0].output.spec.value(quantity.limit, ds[0].item.params)
        text = names.leaf_value(quantity.limit, leaf_value)
        if quantity.limit == "engine.max_thrust_to_weight":
            text += " launch weights"
        ax.annotate(f"limit: {text}", (1.0, v), xycoords=("axes fraction", "data"), ha="right",
                    va="bottom", fontsize=7, color=kw["color"])
    return bool(values)


def draw_panel(ax, drawn, key, burn_only=False, model=None, marks=True, limits=True):
    """One quantity of every flight. model: the extra column's name (closed_form, approximate)
    drawn as the line, the integrated series as markers beside it. Returns which of "limit" and
    "model" the panel drew."""
    quantity = QUANTITIES[key]
    drew = set()
    for d in drawn:
        s = d.item.series
        if quantity.column not in s:
            continue
        idx = rows(d.item, burn_only)
        t = [s["t_s"][i] for i in idx]
        y = [s[quantity.column][i] * quantity.scale for i in idx]
        if all(math.isnan(v) for v in y):
            continue
        drew.add("data")
        symbol, _, unit = quantity.column.partition("_")
        extra = f"{symbol}_{model}_{unit}"
        if model and extra in s:
            drew.add("model")
            ax.plot(t, [s[extra][i] * quantity.scale for i in idx], color=d.colour)
            ax.plot(t, y, linestyle="none", marker="o", markerfacecolor="none",
                    markeredgecolor=d.colour, markeredgewidth=1.0,
                    markevery=max(1, len(idx) // 12))
        else:
            ax.plot(t, y, color=d.colour, linestyle=d.linestyle)
        if marks:
            mark_events(ax, d, quantity, idx)
    if "data" not in drew and drawn:
        ax.text(0.5, 0.5, f"no {quantity.label.split(' (')[0].lower()} in this output",
                transform=ax.transAxes, ha="center", va="center", color="0.4")
    if limits and draw_limits(ax, quantity, drawn):
        drew.add("limit")
    ax.set_ylabel(quantity.label)
    ax.set_xlabel(TIME_LABEL)
    return drew


def mark_events(ax, d, quantity, idx):
    s = d.item.series
    for name, i in events(d.item).items():
        if i in idx and not math.isnan(s[quantity.column][i]):
            ax.plot(s["t_s"][i], s[quantity.column][i] * quantity.scale, linestyle="none",
                    marker=EVENTS[name][0], markersize=EVENTS[name][1], color=d.colour,
                    markerfacecolor="white", zorder=3)


def legend_entries(drawn, by_case_and_strategy, marks, drew, model_names=None):
    handles, labels = [], []
    flying = [d for d in drawn if d.item.status == "ok"]
    if by_case_and_strategy:
        for name, ls in dict.fromkeys((d.strategy, d.linestyle) for d in flying):
            handles.append(style.handle(color="0.2", linestyle=ls))
            labels.append(name)
        for name, c in dict.fromkeys((d.case, d.colour) for d in flying):
            handles.append(style.handle(color=c))
            labels.append(name)
    else:
        for d in flying:
            handles.append(style.handle(color=d.colour, linestyle=d.linestyle))
            labels.append(d.label or names.strategy_name(d.item.strategy))
    for d in drawn:
        if d.item.status != "ok":
            handles.append(style.handle(color=d.colour, linestyle="none", marker="x"))
            labels.append(f"{d.label}: {d.item.status} ({names.shorten(d.item.error, 70)})")
    if model_names and "model" in drew:
        handles += [style.handle(color="0.2"),
                    style.handle(color="0.2", linestyle="none", marker="o", markerfacecolor="none")]
        labels += list(model_names)
    if marks:
        for name, (marker, size) in EVENTS.items():
            handles.append(style.handle(color="0.2", linestyle="none", marker=marker,
                                        markersize=size, markerfacecolor="white"))
            labels.append(name)
    if "limit" in drew:
        handles.append(style.handle(**style.LIMIT_STYLE))
        labels.append("the spec's limit")
    return handles, labels


def figure(outputs, panels=PANELS, columns=2, title=None, burn_only=False, model=None,
           model_names=None, marks=True, limits=True, panel_size=(5.0, 3.0)):
    """The flights of simulate outputs, one panel per quantity (keys of QUANTITIES)."""
    drawn, by_case_and_strategy = arrange(outputs)
    columns = min(columns, len(panels))
    n_rows = math.ceil(len(panels) / columns)
    size = (panel_size[0] * columns, panel_size[1] * n_rows)
    fig, axes = plt.subplots(n_rows, columns, figsize=size, squeeze=False)
    drew = set()
    for ax, key in zip(axes.flat, panels):
        drew |= draw_panel(ax, drawn, key, burn_only, model, marks, limits)
        ax.set_xlim(left=0)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    handles, labels = legend_entries(drawn, by_case_and_strategy, marks, drew, model_names)
    style.legend_below(fig, handles, labels)
    style.title(fig, title if title is not None else names.title_of(outputs))
    fig.tight_layout()
    return fig


def in_plane(outputs):
    """True when a flight left an inclined rail or flew in wind (its series has x_m)."""
    drawn, _ = arrange(outputs)
    return any(fields.PLANE_SERIES[0] in d.item.series for d in drawn)


def draw_trajectory(ax, drawn):
    """The flights in the launch plane: altitude against the distance downrange."""
    for d in drawn:
        s = d.item.series
        if fields.PLANE_SERIES[0] in s:
            x = [v * 1e-3 for v in s[fields.PLANE_SERIES[0]]]
            ax.plot(x, [h * 1e-3 for h in s["h_m"]], color=d.colour, linestyle=d.linestyle)
    ax.set_xlabel("Downrange x (km)")
    ax.set_ylabel("Altitude h (km)")
    ax.set_aspect("equal", adjustable="datalim")


def draw(outputs, options):
    if not in_plane(outputs):
        return figure(outputs, title=options.title)
    # A flight in the launch plane (docs/theory/plane.md): its trajectory and angle of attack too.
    fig = figure(outputs, panels=PANELS + ("aoa",), title=options.title)
    ax = fig.axes[len(PANELS) + 1]  # the grid's last cell, left empty by figure()
    ax.set_visible(True)
    draw_trajectory(ax, arrange(outputs)[0])
    fig.tight_layout()
    return fig
