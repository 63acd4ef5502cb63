"""dispersion: the apogee's spread, a panel per strategy. From the samples file (--samples-out):
a histogram of the samples; from the summary alone: the density its percentiles imply (uniform
between neighbouring percentiles). The 1, 5, 10, 50, 90, 95 and 99th percentiles are marked (the
summary's; the samples' own, type 7, without a summary) and the nominal optimum (the summary's)."""

import math

import matplotlib.pyplot as plt
from matplotlib.patches import Patch

from . import names, style
from .errors import InputError

PERCENTILES = (("p1", 0.01), ("p5", 0.05), ("p10", 0.10), ("p50", 0.50), ("p90", 0.90),
               ("p95", 0.95), ("p99", 0.99))
BINS = 48


def percentile(ordered, p):
    """Type 7 (linear between order statistics), as the summary's."""
    h = (len(ordered) - 1) * p
    lo = math.floor(h)
    hi = min(lo + 1, len(ordered) - 1)
    return ordered[lo] + (h - lo) * (ordered[hi] - ordered[lo])


def statistics(apogees):
    """mean, sd (n - 1) and the percentiles of the samples that flew."""
    n = len(apogees)
    mean = sum(apogees) / n
    sd = math.sqrt(sum((a - mean) ** 2 for a in apogees) / (n - 1)) if n > 1 else math.nan
    ordered = sorted(apogees)
    return dict(mean=mean, sd=sd, count=n, **{k: percentile(ordered, p) for k, p in PERCENTILES})


def implied_density(ax, stats, colour):
    """Bars between neighbouring percentiles, of the probability between them over their width."""
    knots = [(stats[k] * 1e-3, p) for k, p in PERCENTILES if k in stats and math.isfinite(stats[k])]
    for (x0, p0), (x1, p1) in zip(knots, knots[1:]):
        if x1 > x0:
            ax.bar(x0, (p1 - p0) / (x1 - x0), width=x1 - x0, align="edge", color=colour, alpha=0.6,
                   edgecolor="white", linewidth=0.5)
    ax.set_ylabel("Probability density (1/km)")


def mark(ax, stats, nominal_m):
    for j, (key, _) in enumerate(PERCENTILES):
        if key in stats and math.isfinite(stats[key]):
            ax.axvline(stats[key] * 1e-3, color="black", linewidth=0.8, linestyle=":")
            # Two rows of labels: neighbouring percentiles (P1, P5) do not overlap.
            ax.annotate(key.upper(), (stats[key] * 1e-3, 1.0 + 0.07 * (j % 2)),
                        xycoords=("data", "axes fraction"), ha="center", va="bottom", fontsize=8)
    if nominal_m is not None and math.isfinite(nominal_m):
        ax.axvline(nominal_m * 1e-3, **style.OPTIMUM_STYLE)


def panel(ax, strategy, spread, samples, colour):
    name = names.strategy_name(strategy)
    if spread is not None and spread.status != "ok":
        ax.text(0.5, 0.5, f"{spread.status}:\n{names.shorten(spread.error, 60)}",
                transform=ax.transAxes, ha="center", va="center", wrap=True)
        ax.set_title(name)
        return
    flown = [a for a in (samples.apogee_m if samples else []) if math.isfinite(a)]
    stats = spread.apogee if spread is not None else (statistics(flown) if flown else {})
    if flown:
        ax.hist([a * 1e-3 for a in flown], bins=BINS, color=colour, alpha=0.75)
        ax.set_ylabel("Samples")
    elif stats:
        implied_density(ax, stats, colour)
    mark(ax, stats, spread.nominal_apogee_m if spread is not None else None)
    failed = (len(samples.apogee_m) - len(flown)) if samples else (spread.failed if spread else 0)
    summary = (f": mean {stats['mean'] * 1e-3:.2f} km, SD {stats['sd'] * 1e-3:.2f} km"
               if "mean" in stats and "sd" in stats else "")
    note = f"\n{names.number(failed)} samples failed" if failed else ""
    ax.set_title(f"{name}{summary}{note}", pad=24)
    ax.set_xlabel("Apogee above the launch site (km)")


def pair(outputs):
    summaries = [o for o in outputs if o.kind == "dispersion"]
    samples = [o for o in outputs if o.kind == "dispersion-samples"]
    if len(summaries) > 1 or len(samples) > 1:
        raise InputError("dispersion: give one summary, its samples file (--samples-out), or both")
    return (summaries[0] if summaries else None), (samples[0] if samples else None)


def varied(summary, samples):
    vary = (summary.vary if summary else []) or (samples.vary if samples else [])
    parts = [f"{names.split_unit(path)[0]} ~ {dist}" if dist else names.split_unit(path)[0]
             for path, dist in vary]
    return ", ".join(parts)


def draw(outputs, options):
    summary, samples = pair(outputs)
    spreads = {s.strategy: s for s in summary.items} if summary else {}
    sampled = {s.strategy: s for s in samples.items} if samples else {}
    strategies = list(dict.fromkeys(list(spreads) + list(sampled)))
    if not strategies:
        raise InputError(f"{outputs[0].name}: no strategy in it")
    fig, axes = plt.subplots(1, len(strategies), figsize=(5.0 * len(strategies), 4.2),
                             squeeze=False)
    for i, (ax, strategy) in enumerate(zip(axes.flat, strategies)):
        panel(ax, strategy, spreads.get(strategy), sampled.get(strategy), style.colour(i))
    n = len(samples.items[0].apogee_m) if samples and samples.items else None
    n = n or (summary.meta.get("sample_count") if summary else None)
    source = (f"{n} samples" if samples else f"the summary's percentiles ({n} samples)" if n
              else "the summary's percentiles")
    heading = names.title_of([summary or samples]) if options.title is None else options.title
    spread = varied(summary, samples) or "varied leaves"
    style.title(fig, f"{heading}\nApogee dispersion: {spread}; {source}", y=1.02)
    handles = [Patch(color="0.55", alpha=0.75),
               style.handle(color="black", linewidth=0.8, linestyle=":")]
    labels = ["samples" if samples else "density implied by the percentiles",
              "percentiles P1, P5, P10, P50, P90, P95, P99"
              + ("" if summary else " of the samples")]
    if summary:
        handles.append(style.handle(**style.OPTIMUM_STYLE))
        labels.append("nominal optimum")
    fig.tight_layout()
    style.legend_below(fig, handles, labels)
    return fig
