"""Reading apogee's outputs: which output a file holds (optimize, simulate, its --summary, curve,
dispersion, its samples, size) in whichever format (CSV, JSON, JSON Lines; `-` is standard input),
turned into one shape per kind whatever the format, so that the pictures never see a format.

JSON names its kind in meta.schema; CSV has no meta and is told by its header (`apogee fields
KIND` lists each output's columns); a JSON Lines file of samples has no meta either. Numbers are
floats, NaN where the output has none (a failed point, an empty cell, null); a swept value that is
not a number (a model's name) stays text."""

import csv
import io
import json
import math
import re
import sys
from dataclasses import dataclass, field
from typing import Optional

from .errors import InputError
from .names import shorten
from .spec import Spec, spec_of_meta

NAN = math.nan
KINDS = ("optimize", "simulate", "simulate-summary", "curve", "dispersion", "dispersion-samples",
         "size")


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
    """simulate: one flight's series (columns as in the CSV; `phase` is text)."""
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
    """curve: apogee_m and approximate_apogee_m against phi_percent, lists of one length."""
    points: dict = field(default_factory=dict)


@dataclass
class Spread:
    """dispersion: one strategy's statistics of the apogee (mean, sd, p1 ... p99)."""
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
    kind: str
    name: str           # the file as the user named it ("standard input" for -)
    items: list
    swept: list
    spec: Spec
    meta: dict = field(default_factory=dict)
    vary: list = field(default_factory=list)   # dispersion: the varied leaves (and distributions)


# ---------------------------------------------------------------------------------------------
# Cells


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


def swept_value(cell):
    try:
        return float(cell)
    except ValueError:
        return cell


def text(value):
    return value if isinstance(value, str) else ""


MOTOR_IN_MODEL = re.compile(r"^motor (\S+?):")


def motor_of(case, meta):
    """The motor's name: the row's own, or the thrust model's description ("motor NAME: ...")."""
    for models in ((case.get("derived") or {}).get("models"), meta.get("models")):
        found = MOTOR_IN_MODEL.match(text((models or {}).get("thrust")))
        if found:
            return found.group(1)
    return None


# ---------------------------------------------------------------------------------------------
# Reading a file


def read_text(path):
    """The text of a file, or of standard input for `-`."""
    try:
        data = sys.stdin.buffer.read() if path == "-" else open(path, "rb").read()
    except OSError as e:
        raise InputError(f"{path}: cannot read it ({e.strerror})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not text (an apogee output is UTF-8 CSV, JSON or JSON Lines)") \
            from None


def read_output(path, spec=None):
    """The Output a file holds; spec (--spec FILE) replaces the meta's when given."""
    name = "standard input" if path == "-" else path
    try:
        return parse(read_text(path), name, None if path == "-" else path, spec)
    except InputError as e:
        message = str(e)
        raise InputError(message if message.startswith(name) else f"{name}: {message}") from None


def parse(text, name, path=None, spec=None):
    stripped = text.lstrip()
    if not stripped:
        raise InputError("empty: no apogee output in it")
    if stripped[0] in "{[":
        return parse_json(stripped, name, path, spec)
    return parse_csv(text, name, spec)


def parse_json(text, name, path, spec):
    try:
        docs = [json.loads(text)]
    except json.JSONDecodeError as whole:
        docs = []
        for n, line in enumerate(text.splitlines(), 1):
            if line.strip():
                try:
                    docs.append(json.loads(line))
                except json.JSONDecodeError:
                    why = whole.msg if not docs else "a line is not JSON"
                    raise InputError(f"line {n if docs else whole.lineno}: not JSON or JSON "
                                     f"Lines ({why})") from None
    if not all(isinstance(d, dict) for d in docs):
        raise InputError("not an apogee output (JSON that is not an object)")
    first = docs[0]
    if "meta" in first and len(docs) > 1:              # JSON Lines: meta, then one case a line
        first = {"meta": first["meta"], "cases": docs[1:]}
    elif "sample" in first and "values" in first:      # dispersion samples, JSON Lines
        return samples_from_json(docs, name, spec)
    elif len(docs) > 1:
        raise InputError("JSON Lines whose first line is neither {\"meta\": ...} nor a sample")
    meta = first.get("meta")
    if not isinstance(meta, dict):
        raise InputError("not an apogee output (JSON without meta)")
    schema = meta.get("schema")
    readers = {"apogee.optimize": optimize_from_json, "apogee.simulate": simulate_from_json,
               "apogee.curve": curve_from_json, "apogee.dispersion": dispersion_from_json,
               "apogee.size": size_from_json}
    if schema not in readers:
        raise InputError(f"meta.schema {shorten(repr(schema), 40)} is not an output plot draws "
                         "(apogee.optimize, .simulate, .curve, .dispersion, .size)")
    try:
        return readers[schema](first, meta, name, spec or spec_of_meta(meta, path))
    except (KeyError, TypeError, AttributeError, IndexError) as e:
        raise InputError(f"{schema} output not as `apogee fields` describes it "
                         f"({type(e).__name__}: {shorten(e, 60)})") from None


# ---------------------------------------------------------------------------------------------
# JSON


def case_of(case):
    params = case.get("parameters") or {}
    return dict(case=int(case.get("case", 0)), params=dict(params),
                status=text(case.get("status")) or "ok", error=text(case.get("error")))


def cases_of(doc):
    cases = doc.get("cases")
    if not isinstance(cases, list) or not all(isinstance(c, dict) for c in cases):
        raise InputError("no list of cases")
    return cases


def strategies_in(case):
    """The strategies of an optimize case: its keys that hold a strategy's result."""
    return [k for k, v in case.items() if isinstance(v, dict) and "status" in v]


def optimize_from_json(doc, meta, name, spec):
    points = []
    for case in cases_of(doc):
        common = case_of(case)
        keys = strategies_in(case)
        if not keys:  # the whole case failed
            points.append(Point(**dict(common, strategy=None)))
        for key in keys:
            best = case[key].get("best_time_scale")  # the motor's own row beside it
            for strategy, s in ((key, case[key]), (f"{key}_best_time_scale", best)):
                if not isinstance(s, dict):
                    continue
                where = f"case {common['case']}, {strategy}.apogee_m"
                points.append(Point(**dict(common, strategy=strategy, status=text(s.get("status")),
                                           error=text(s.get("error"))),
                                    apogee_m=number(s.get("apogee_m"), where),
                                    motor=s.get("motor") or motor_of(case, meta),
                                    time_scale=s.get("time_scale")))
    return Output("optimize", name, points, list(meta.get("swept", [])), spec, meta)


def simulate_from_json(doc, meta, name, spec):
    cases = cases_of(doc)
    if not any("series" in c for c in cases) and any("summary" in c for c in cases):
        return summary_from_json(cases, meta, name, spec)
    flights = []
    for case in cases:
        series = {}
        for column, values in (case.get("series") or {}).items():
            where = f"case {case.get('case')}, series.{column}"
            series[column] = (list(map(text, values)) if column == "phase"
                              else [number(v, where) for v in values])
        flights.append(Flight(**case_of(case), strategy=case.get("strategy"), series=series,
                              motor=motor_of(case, meta), time_scale=case.get("time_scale")))
    return Output("simulate", name, flights, list(meta.get("swept", [])), spec, meta)


def summary_from_json(cases, meta, name, spec):
    solutions = []
    for case in cases:
        for solution, values in (case.get("summary") or {"": {}}).items():
            where = f"case {case.get('case')}, summary.{solution}"
            numbers = {k: number(v, f"{where}.{k}") for k, v in values.items()}
            solutions.append(Solution(**case_of(case), strategy=case.get("strategy"),
                                      solution=solution, values=numbers))
    return Output("simulate-summary", name, solutions, list(meta.get("swept", [])), spec, meta)


def curve_from_json(doc, meta, name, spec):
    curves = []
    for case in cases_of(doc):
        columns = ("phi_percent", "apogee_m", "approximate_apogee_m")
        points = {c: [number(p.get(c), f"case {case.get('case')}, points.{c}")
                      for p in case.get("points") or []] for c in columns}
        curves.append(Curve(**case_of(case), strategy=case.get("strategy"), points=points))
    return Output("curve", name, curves, list(meta.get("swept", [])), spec, meta)


def dispersion_from_json(doc, meta, name, spec):
    spreads = []
    for s in doc["strategies"]:
        where = f"strategies: {s.get('strategy')}"
        stats = {k: number(v, f"{where}.apogee_m.{k}")
                 for k, v in (s.get("apogee_m") or {}).items()}
        spreads.append(Spread(text(s.get("strategy")), text(s.get("status")), text(s.get("error")),
                              number(s.get("nominal_apogee_m"), f"{where}.nominal_apogee_m"), stats,
                              number(s.get("failed") or 0, f"{where}.failed")))
    vary = [(v.get("path"), v.get("distribution")) for v in meta.get("vary", [])
            if isinstance(v, dict)]
    return Output("dispersion", name, spreads, [], spec, meta, vary)


def samples_from_json(lines, name, spec):
    strategies = [k for k, v in lines[0].items() if isinstance(v, dict) and k != "values"]
    series = {s: [] for s in strategies}
    for n, line in enumerate(lines, 1):
        for s in strategies:
            result = line.get(s) if isinstance(line.get(s), dict) else {}
            series[s].append(number(result.get("apogee_m"), f"line {n}: {s}.apogee_m"))
    vary = [(leaf, None) for leaf in (lines[0].get("values") or {})]
    return Output("dispersion-samples", name, [Samples(s, v) for s, v in series.items()], [],
                  spec or Spec(), {}, vary)


def size_from_json(doc, meta, name, spec):
    sizes = [Size(text(s.get("strategy")), text(s.get("status")), text(s.get("error")),
                  number(s.get("value"), f"{s.get('strategy')}.value"),
                  number(s.get("apogee_m"), f"{s.get('strategy')}.apogee_m"),
                  text(doc.get("solve_for")), number(doc.get("target_apogee_m"), "target_apogee_m"))
             for s in doc["strategies"]]
    return Output("size", name, sizes, [], spec, meta)


# ---------------------------------------------------------------------------------------------
# CSV (no meta: the header tells the kind)


def csv_kind(header):
    h = set(header)
    if {"t_s", "h_m", "strategy"} <= h:
        return "simulate"
    if {"solution", "apogee_m", "strategy"} <= h:
        return "simulate-summary"
    if {"phi_percent", "apogee_m"} <= h:
        return "curve"
    if {"quantity", "p50", "nominal_apogee_m"} <= h:
        return "dispersion"
    if header[0] == "sample" and any(c.endswith("_apogee_m") and "." not in c for c in header):
        return "dispersion-samples"
    if {"solve_for", "value", "strategy"} <= h:
        return "size"
    if {"case", "strategy", "apogee_m", "status"} <= h:
        return "optimize"
    return None


def parse_csv(text, name, spec):
    try:
        rows = list(csv.reader(io.StringIO(text)))
    except csv.Error as e:
        raise InputError(f"not CSV, JSON or JSON Lines ({e})") from None
    header = rows[0]
    kind = csv_kind(header)
    if kind is None:
        raise InputError(f"not an apogee output: CSV header {shorten(','.join(header), 60)!r} is "
                         "none of optimize, simulate, curve, dispersion or size (`apogee fields "
                         "KIND`)")
    records = []
    for n, row in enumerate(rows[1:], 2):
        if not row:
            continue
        if len(row) != len(header):
            raise InputError(f"line {n}: {len(row)} cells under a header of {len(header)}")
        records.append((n, dict(zip(header, row))))
    spec = spec or Spec()
    readers = {"optimize": optimize_from_csv, "simulate": simulate_from_csv,
               "simulate-summary": summary_from_csv, "curve": curve_from_csv,
               "dispersion": dispersion_from_csv, "dispersion-samples": samples_from_csv,
               "size": size_from_csv}
    try:
        return readers[kind](header, records, name, spec)
    except (KeyError, ValueError) as e:
        raise InputError(f"{kind} CSV not as `apogee fields` describes it "
                         f"({type(e).__name__}: {shorten(e, 60)})") from None


def swept_of(header):
    """The swept leaves: the columns between case and strategy."""
    return header[header.index("case") + 1: header.index("strategy")]


def index(cell, where):
    value = number(cell, where)
    if not math.isfinite(value) or value != int(value):
        raise InputError(f"{where}: {shorten(repr(cell), 40)} is not a case number")
    return int(value)


def case_of_row(row, swept):
    return dict(case=index(row["case"], "case"), params={k: swept_value(row[k]) for k in swept},
                strategy=row["strategy"] or None, status=row.get("status") or "ok",
                error=row.get("error", ""))


def groups(records, swept):
    """Consecutive rows of one case and strategy (a flight, a curve)."""
    out = []
    for n, row in records:
        key = (row["case"], row["strategy"])
        if not out or out[-1][0] != key:
            out.append((key, case_of_row(row, swept), []))
        out[-1][2].append((n, row))
    return out


def optimize_from_csv(header, records, name, spec):
    swept = swept_of(header)
    points = [Point(**case_of_row(row, swept),
                    apogee_m=number(row["apogee_m"], f"line {n}: apogee_m"),
                    motor=row.get("motor") or None,
                    time_scale=number(row.get("time_scale"), f"line {n}: time_scale"))
              for n, row in records]
    return Output("optimize", name, points, swept, spec)


def simulate_from_csv(header, records, name, spec):
    swept = swept_of(header)
    columns = header[header.index("strategy") + 1: header.index("status")]
    flights = []
    for _, common, rows in groups(records, swept):
        series = {c: ([row[c] for _, row in rows] if c == "phase" else
                      [number(row[c], f"line {n}: {c}") for n, row in rows]) for c in columns}
        if common["status"] != "ok":
            series = {}
        flights.append(Flight(**common, series=series, motor=spec.motor()))
    return Output("simulate", name, flights, swept, spec)


def summary_from_csv(header, records, name, spec):
    swept = swept_of(header)
    columns = header[header.index("solution") + 1: header.index("status")]
    solutions = [Solution(**case_of_row(row, swept), solution=row["solution"],
                          values={c: number(row[c], f"line {n}: {c}") for c in columns})
                 for n, row in records]
    return Output("simulate-summary", name, solutions, swept, spec)


def curve_from_csv(header, records, name, spec):
    swept = swept_of(header)
    curves = []
    for _, common, rows in groups(records, swept):
        points = {c: [number(row.get(c), f"line {n}: {c}") for n, row in rows]
                  for c in ("phi_percent", "apogee_m", "approximate_apogee_m")}
        curves.append(Curve(**common, points=points))
    return Output("curve", name, curves, swept, spec)


def dispersion_from_csv(header, records, name, spec):
    spreads = []
    stats = [c for c in header[header.index("count"):] if c != "error"]
    for n, row in records:
        if row["quantity"] not in ("apogee_m", ""):
            continue  # the statistics of the loads
        if any(s.strategy == row["strategy"] for s in spreads):
            continue
        spreads.append(Spread(row["strategy"], row["status"], row.get("error", ""),
                              number(row["nominal_apogee_m"], f"line {n}: nominal_apogee_m"),
                              {c: number(row[c], f"line {n}: {c}") for c in stats if row[c] != ""},
                              number(row.get("failed") or 0, f"line {n}: failed")))
    return Output("dispersion", name, spreads, [], spec)


def samples_from_csv(header, records, name, spec):
    strategies = [c[: -len("_apogee_m")] for c in header
                  if c.endswith("_apogee_m") and "." not in c]
    samples = [Samples(s, [number(row[f"{s}_apogee_m"], f"line {n}: {s}_apogee_m")
                           for n, row in records]) for s in strategies]
    vary = [(c, None) for c in header[1:] if "." in c]
    return Output("dispersion-samples", name, samples, [], spec, {}, vary)


def size_from_csv(header, records, name, spec):
    sizes = [Size(row["strategy"], row["status"], row.get("error", ""),
                  number(row["value"], f"line {n}: value"),
                  number(row["apogee_m"], f"line {n}: apogee_m"),
                  row["solve_for"], number(row["target_apogee_m"], f"line {n}: target_apogee_m"))
             for n, row in records]
    return Output("size", name, sizes, [], spec)
