"""Several flights or curves in one picture (strategies, cases, files): the name of each in the
legend (strategy, motor, time scale; the swept values; the file where two would be named alike)
and its colour and line style (a colour per case and a line style per strategy when both vary,
else a colour each)."""

import math
from dataclasses import dataclass

from . import names, style


@dataclass
class Drawn:
    """A flight or a curve as drawn: its output, its names in the legend, its colour and style."""
    item: object
    output: object
    strategy: str
    case: str
    colour: str = "black"
    linestyle: object = "-"

    @property
    def label(self):
        return ", ".join(p for p in (self.strategy, self.case) if p)


def strategy_label(flight):
    """'thrust curve, M1670-BS, time scale 2': the strategy, the motor, the time scale flown."""
    parts = [names.strategy_name(flight.strategy)]
    if flight.motor:
        parts.append(flight.motor)
    if flight.time_scale is not None and not math.isnan(flight.time_scale):
        parts.append(f"time scale {names.number(flight.time_scale)}")
    return ", ".join(parts)


def arrange(outputs):
    """The flights (or curves) of the outputs with their legend names, colours and line styles.
    Files are named where two flights would otherwise have the same name."""
    drawn = [Drawn(f, o, strategy_label(f) if hasattr(f, "motor") else
                   names.strategy_name(f.strategy), names.case_label(f.params))
             for o in outputs for f in o.items]
    labels = [d.label for d in drawn]
    if len(outputs) > 1 and len(set(labels)) < len(labels):
        for d in drawn:
            d.case = ", ".join(p for p in (d.case, d.output.name) if p)
    strategies = list(dict.fromkeys(d.strategy for d in drawn))
    cases = list(dict.fromkeys(d.case for d in drawn))
    for i, d in enumerate(drawn):
        if len(strategies) > 1 and len(cases) > 1:
            d.colour = style.colour(cases.index(d.case))
            d.linestyle = style.linestyle(strategies.index(d.strategy))
        else:
            d.colour = style.colour(i)
    return drawn, len(strategies) > 1 and len(cases) > 1
