"""What an output holds, one shape per kind whatever its format (CSV, JSON, JSON Lines): the
readers (read_csv.py, read_json.py) fill these, the pictures read only these. Numbers are floats,
NaN where the output has none (a failed point, an empty cell, null); a swept value that is not a
number (a model's name) stays text."""

import math
from dataclasses import dataclass, field
from typing import Optional

from .errors import InputError
from .names import shorten
from .spec import Spec

NAN = math.nan


@dataclass
class Case:
    """What every row of a sweep has: the case's index, its swept values and the strategy."""
    case: int
    params: dict
    strategy: Optional[str]
    status: str
    error: str


@dataclass
class Point(Case):
    """optimize: one strategy's optimum in one case."""
    apogee_m: float = NAN
    motor: Optional[str] = None
    time_scale: Optional[float] = None


@dataclass
class Flight(Case):
    """simulate: one flight's series (fields.SERIES and the model's extra columns; `phase` is
    text)."""
    series: dict = field(default_factory=dict)
    motor: Optional[str] = None
    time_scale: Optional[float] = None


@dataclass
class Solution(Case):
    """simulate --summary: one solution (implicit, closed_form, ...) of one flight."""
    solution: str = ""
    values: dict = field(default_factory=dict)


@dataclass
class Curve(Case):
    """curve: fields.CURVE, each a list of one length."""
    points: dict = field(default_factory=dict)


@dataclass
class Spread:
    """dispersion: one strategy's statistics of the apogee (fields.STATISTICS)."""
    strategy: str
    status: str
    error: str
    nominal_apogee_m: float
    apogee: dict
    failed: float = 0


@dataclass
class Samples:
    """dispersion --samples-out: one strategy's apogee in each sample (NaN: the sample failed)."""
    strategy: str
    apogee_m: list


@dataclass
class Size:
    """size: one strategy's value of the sized leaf."""
    strategy: str
    status: str
    error: str
    value: float
    apogee_m: float
    solve_for: str
    target_apogee_m: float


@dataclass
class Output:
    """One file: its kind (a key of fields.READ), its name as the user gave it ("standard input"
    for -), its items (the shapes above), the swept leaves and the spec."""
    kind: str
    name: str
    items: list
    swept: list
    spec: Spec
    meta: dict = field(default_factory=dict)
    vary: list = field(default_factory=list)   # dispersion: (varied leaf, distribution or None)


def number(value, where):
    """A float from a JSON value or a CSV cell; NaN for null or an empty cell."""
    if value is None or value == "":
        return NAN
    if isinstance(value, bool):
        raise InputError(f"{where}: {value} is not a number")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise InputError(f"{where}: {shorten(repr(value), 40)} is not a number") from None


def text(value):
    return value if isinstance(value, str) else ""
