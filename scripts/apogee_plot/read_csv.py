"""apogee's CSV outputs as items.Output. CSV has no meta: the header tells the kind, by a column
only that output has (as `apogee compare` tells them); the swept leaves are the columns between
`case` and `strategy`. Without --spec a CSV picture has no description, limits or motor."""

import csv
import io
import math

from . import fields
from .errors import InputError
from .items import (Curve, Flight, Output, Point, Samples, Size, Solution, Spread, number)
from .names import shorten
from .spec import Spec

# The first of these columns in the header names the output.
SIGNATURES = (("t_s", "simulate"), ("solution", "simulate-summary"), ("phi_percent", "curve"),
              ("quantity", "dispersion"), ("target_apogee_m", "size"),
              ("search_status", "optimize"))
SAMPLE_SUFFIX = "_apogee_m"   # dispersion --samples-out: STRATEGY_apogee_m, one column each


def kind_of(header):
    for column, kind in SIGNATURES:
        if column in header:
            return kind
    if header[0] == "sample" and any(c.endswith(SAMPLE_SUFFIX) for c in header):
        return "dispersion-samples"
    return None


def parse_csv(text, name, spec):
    try:
        rows = list(csv.reader(io.StringIO(text)))
    except csv.Error as e:
        raise InputError(f"not CSV, JSON or JSON Lines ({e})") from None
    header = rows[0]
    kind = kind_of(header)
    if kind is None:
        raise InputError(f"not an apogee output: CSV header {shorten(','.join(header), 60)!r} is "
                         "none of optimize, simulate, curve, dispersion or size (`apogee fields "
                         "OUTPUT` lists their columns)")
    records = []
    for n, row in enumerate(rows[1:], 2):
        if row:
            if len(row) != len(header):
                raise InputError(f"line {n}: {len(row)} cells under a header of {len(header)}")
            records.append((n, dict(zip(header, row))))
    try:
        return READERS[kind](header, records, name, spec or Spec())
    except (KeyError, ValueError) as e:
        raise InputError(f"{kind} CSV not as `apogee fields {kind}` describes it "
                         f"({type(e).__name__}: {shorten(e, 60)})") from None


def swept_of(header):
    return header[header.index("case") + 1: header.index("strategy")]


def swept_value(cell):
    try:
        return float(cell)
    except ValueError:
        return cell


def case_of(row, swept, n):
    index = number(row["case"], f"line {n}: case")
    if not math.isfinite(index) or index != int(index):
        raise InputError(f"line {n}: case {shorten(repr(row['case']), 40)} is not a case number")
    return dict(case=int(index), params={k: swept_value(row[k]) for k in swept},
                strategy=row["strategy"] or None, status=row.get("status") or "ok",
                error=row.get("error", ""))


def groups(records, swept):
    """Consecutive rows of one case and strategy (a flight, a curve): (case_of, rows) each."""
    out = []
    for n, row in records:
        key = (row["case"], row["strategy"])
        if not out or out[-1][0] != key:
            out.append((key, case_of(row, swept, n), []))
        out[-1][2].append((n, row))
    return [(common, rows) for _, common, rows in out]


def numbers(rows, column):
    return [number(row.get(column), f"line {n}: {column}") for n, row in rows]


def optimize(header, records, name, spec):
    swept = swept_of(header)
    points = [Point(**case_of(row, swept, n),
                    apogee_m=number(row["apogee_m"], f"line {n}: apogee_m"),
                    motor=row.get("motor") or None,
                    time_scale=number(row.get("time_scale"), f"line {n}: time_scale"))
              for n, row in records]
    return Output("optimize", name, points, swept, spec)


def simulate(header, records, name, spec):
    """A flight per case and strategy: fields.SERIES and the model's extra columns (those
    between strategy and status, e.g. v_closed_form_m_s)."""
    swept = swept_of(header)
    columns = header[header.index("strategy") + 1: header.index("status")]
    flights = []
    for common, rows in groups(records, swept):
        series = ({} if common["status"] != "ok" else
                  {c: [row[c] for _, row in rows] if c == "phase" else numbers(rows, c)
                   for c in columns})
        flights.append(Flight(**common, series=series, motor=spec.motor()))
    return Output("simulate", name, flights, swept, spec)


def summary(header, records, name, spec):
    swept = swept_of(header)
    solutions = [Solution(**case_of(row, swept, n), solution=row["solution"],
                          values={c: number(row[c], f"line {n}: {c}") for c in fields.SUMMARY[1:]})
                 for n, row in records]
    return Output("simulate-summary", name, solutions, swept, spec)


def curve(header, records, name, spec):
    swept = swept_of(header)
    curves = [Curve(**common, points={c: numbers(rows, c) for c in fields.CURVE})
              for common, rows in groups(records, swept)]
    return Output("curve", name, curves, swept, spec)


def dispersion(header, records, name, spec):
    """A strategy's row of the apogee (quantity apogee_m; empty where the strategy failed); the
    rows of the peak loads are not drawn."""
    spreads = []
    for n, row in records:
        if row["quantity"] in ("apogee_m", "") and row["strategy"] not in (
                s.strategy for s in spreads):
            stats = {c: number(row[c], f"line {n}: {c}") for c in fields.STATISTICS if row[c]}
            spreads.append(Spread(row["strategy"], row["status"], row.get("error", ""),
                                  number(row["nominal_apogee_m"], f"line {n}: nominal_apogee_m"),
                                  stats, number(row.get("failed") or 0, f"line {n}: failed")))
    return Output("dispersion", name, spreads, [], spec)


def samples(header, records, name, spec):
    """A column STRATEGY_apogee_m per strategy; the varied leaves are the columns with a dot."""
    strategies = [c[: -len(SAMPLE_SUFFIX)] for c in header
                  if c.endswith(SAMPLE_SUFFIX) and "." not in c]
    items = [Samples(s, numbers(records, s + SAMPLE_SUFFIX)) for s in strategies]
    vary = [(c, None) for c in header[1:] if "." in c]
    return Output("dispersion-samples", name, items, [], spec, {}, vary)


def size(header, records, name, spec):
    sizes = [Size(row["strategy"], row["status"], row.get("error", ""),
                  number(row["value"], f"line {n}: value"),
                  number(row["apogee_m"], f"line {n}: apogee_m"),
                  row["solve_for"], number(row["target_apogee_m"], f"line {n}: target_apogee_m"))
             for n, row in records]
    return Output("size", name, sizes, [], spec)


READERS = {"optimize": optimize, "simulate": simulate, "simulate-summary": summary,
           "curve": curve, "dispersion": dispersion, "dispersion-samples": samples, "size": size}
