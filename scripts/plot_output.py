#!/usr/bin/python3
"""Draws any apogee output as a figure (PNG), whatever the model.

    /usr/bin/python3 scripts/plot_output.py OUTPUT.json -o FIGURE.png [--strategy NAME]

- `apogee optimize` output (JSON or JSON Lines): the apogee of each strategy against the swept
  parameter (one swept parameter: one line per strategy; two: one line per value of the second,
  for --strategy, default the first strategy present). Failed cases are left out (gaps).
- `apogee simulate` output (JSON): altitude, velocity and thrust against time, one line per case.

Use Debian's Python (python3-matplotlib; `scripts/setup --with-plots`). Output is deterministic
(Agg backend, fixed size and DPI, no date metadata).
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STRATEGIES = ("constant_q", "constant_mdot", "optimal")


def read_output(path):
    """(meta, cases) of a JSON or JSON Lines output."""
    with open(path) as f:
        text = f.read()
    try:
        doc = json.loads(text)
        return doc["meta"], doc["cases"]
    except json.JSONDecodeError:
        lines = [json.loads(line) for line in text.splitlines() if line.strip()]
        return lines[0]["meta"], lines[1:]


def plot_optimize(meta, cases, strategy):
    swept = meta["swept"]
    if not 1 <= len(swept) <= 2:
        sys.exit(f"plot_output.py: optimize output with {len(swept)} swept parameters; "
                 "1 or 2 can be drawn")
    ok = [c for c in cases if c.get("status", "ok") == "ok"]
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    x_name = swept[0]
    if len(swept) == 1:
        for s in STRATEGIES:
            pts = [(c["parameters"][x_name], c[s]["apogee_m"] / 1000) for c in ok if s in c]
            if pts:
                ax.plot(*zip(*pts), marker="o", ms=3, label=s)
    else:
        s = strategy or next(s for s in STRATEGIES if any(s in c for c in ok))
        groups = {}
        for c in ok:
            if s in c:
                groups.setdefault(c["parameters"][swept[1]], []).append(
                    (c["parameters"][x_name], c[s]["apogee_m"] / 1000))
        for value, pts in groups.items():
            ax.plot(*zip(*sorted(pts)), marker="o", ms=3, label=f"{swept[1]} = {value:g}")
        ax.set_title(s)
    ax.set_xlabel(x_name)
    ax.set_ylabel("apogee (km)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_simulate(cases):
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), dpi=120, sharex=True)
    for c in cases:
        if c.get("status", "ok") != "ok" or "series" not in c:
            continue
        s = c["series"]
        label = ", ".join(f"{k} = {v:g}" for k, v in c.get("parameters", {}).items()) or f"case {c['case']}"
        axes[0].plot(s["t_s"], [h / 1000 for h in s["h_m"]], label=label)
        axes[1].plot(s["t_s"], s["v_m_s"])
        axes[2].plot(s["t_s"], [t / 1000 for t in s["thrust_N"]])
    for ax, name in zip(axes, ("altitude (km)", "velocity (m/s)", "thrust (kN)")):
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
    axes[2].set_xlabel("time (s)")
    axes[0].legend(fontsize=8)
    return fig


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("output", help="an apogee optimize or simulate output (JSON or JSON Lines)")
    p.add_argument("-o", "--out", required=True, help="the PNG to write")
    p.add_argument("--strategy", choices=STRATEGIES, help="with two swept parameters")
    a = p.parse_args()
    meta, cases = read_output(a.output)
    schema = meta.get("schema", "")
    if schema == "apogee.optimize":
        fig = plot_optimize(meta, cases, a.strategy)
    elif schema == "apogee.simulate":
        fig = plot_simulate(cases)
    else:
        sys.exit(f"plot_output.py: {a.output}: schema {schema!r} is not optimize or simulate")
    fig.tight_layout()
    fig.savefig(a.out, format="png", metadata={"Software": None})


if __name__ == "__main__":
    main()
