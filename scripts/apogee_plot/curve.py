"""curve: the apogee against the offset phi from the optimum, a line per case (and strategy, and
file), the optimum at phi = 0 marked: the paper's Fig. 2 (constant q, Eq. 30) and Fig. 4
(constant mass flow, Eq. 31, with the approximate model's apogee dashed). A phi out of reach (no
constant flow lifts off) is a gap."""

import math

import matplotlib.pyplot as plt

from . import names, style
from .overlay import arrange

PHI = {
    "constant_q": "φ = (q − q_opt)/q_opt (Eq. 30)",
    "constant_mdot": "φ = (v_r − v_r,opt)/v_r,opt (Eq. 31)",
}
PHI_LABEL = "Offset from the optimum φ (%)"
APOGEE_LABEL = "Apogee above the launch site (km)"


def km(values):
    return [v * 1e-3 for v in values]


def axes_title(strategies):
    if len(strategies) == 1:
        s = strategies[0]
        name = names.strategy_name(s)
        return f"{name[:1].upper()}{name[1:]}: apogee against {PHI.get(s, 'φ')}"
    return "Apogee against φ: " + "; ".join(f"{names.strategy_name(s)}, {PHI.get(s, 'φ')}"
                                            for s in strategies)


def draw_curves(ax, outputs):
    """The curves on ax and the legend beneath them; True when an approximate model is drawn."""
    drawn, _ = arrange(outputs)
    approximate = False
    handles, labels = [], []
    for d in drawn:
        p = d.item.points
        if d.item.status != "ok" or not p.get("phi_percent"):
            handles.append(style.handle(color=d.colour, linestyle="none", marker="x"))
            labels.append(f"{d.label}: {d.item.status} ({names.shorten(d.item.error, 60)})")
            continue
        line, = ax.plot(p["phi_percent"], km(p["apogee_m"]), color=d.colour, linestyle=d.linestyle)
        handles.append(line)
        labels.append(d.label)
        if any(math.isfinite(v) for v in p.get("approximate_apogee_m", [])):
            ax.plot(p["phi_percent"], km(p["approximate_apogee_m"]), color=d.colour,
                    **style.APPROXIMATE_STYLE)
            approximate = True
    ax.axvline(0.0, **style.OPTIMUM_STYLE)
    handles.append(style.handle(**style.OPTIMUM_STYLE))
    labels.append("optimum (Eq. 20b), φ = 0")
    if approximate:
        handles += [style.handle(color="0.25"),
                    style.handle(color="0.25", **style.APPROXIMATE_STYLE)]
        labels += ["implicit scheme (Eq. 17)", "approximate model (Eqs. 10-13)"]
    ax.legend(handles, labels, loc="lower center", ncol=2 if approximate else 1)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo - 0.25 * (hi - lo), hi)  # room for the legend below the curves
    ax.set_xlabel(PHI_LABEL)
    ax.set_ylabel(APOGEE_LABEL)
    strategies = list(dict.fromkeys(c.strategy for o in outputs for c in o.items if c.strategy))
    ax.set_title(axes_title(strategies))


def draw(outputs, options, axes_heading=None):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    draw_curves(ax, outputs)
    if axes_heading:
        ax.set_title(axes_heading)
    style.title(fig, options.title if options.title is not None else names.title_of(outputs))
    fig.tight_layout()
    return fig
