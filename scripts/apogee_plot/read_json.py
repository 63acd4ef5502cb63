"""apogee's JSON and JSON Lines outputs as items.Output: meta.schema names the kind; JSON Lines is
the meta on its first line and a case a line, or (dispersion --samples-out) a sample a line."""

import json
import re

from . import fields
from .errors import InputError
from .items import (Curve, Flight, Output, Point, Samples, Size, Solution, Spread, number, text)
from .names import shorten
from .spec import Spec, spec_of_meta

MOTOR_IN_MODEL = re.compile(r"^motor (\S+?):")


def documents(text):
    """The JSON values of a JSON or JSON Lines text."""
    try:
        return [json.loads(text)]
    except json.JSONDecodeError as whole:
        docs = []
        for n, line in enumerate(text.splitlines(), 1):
            if line.strip():
                try:
                    docs.append(json.loads(line))
                except json.JSONDecodeError:
                    if not docs:
                        raise InputError(f"line {whole.lineno}: not JSON or JSON Lines "
                                         f"({whole.msg})") from None
                    raise InputError(f"line {n}: not JSON (a JSON Lines output's line)") from None
        return docs


def parse_json(text, name, path, spec):
    docs = documents(text)
    if not all(isinstance(d, dict) for d in docs):
        raise InputError("not an apogee output (JSON that is not an object)")
    first = docs[0]
    if "sample" in first and "values" in first:
        return samples(docs, name, spec)
    if len(docs) > 1:
        if "meta" not in first:
            raise InputError("JSON Lines whose first line is neither {\"meta\": ...} nor a sample")
        first = {"meta": first["meta"], "cases": docs[1:]}
    meta = first.get("meta")
    if not isinstance(meta, dict):
        raise InputError("not an apogee output (JSON without meta)")
    schema = meta.get("schema")
    if schema not in READERS:
        raise InputError(f"meta.schema {shorten(repr(schema), 40)} is not an output plot draws "
                         "(apogee.optimize, .simulate, .curve, .dispersion, .size)")
    try:
        return READERS[schema](first, meta, name, spec or spec_of_meta(meta, path))
    except (KeyError, TypeError, AttributeError, IndexError) as e:
        raise InputError(f"{schema} output not as `apogee fields` describes it "
                         f"({type(e).__name__}: {shorten(e, 60)})") from None


def case_of(case):
    return dict(case=int(case.get("case", 0)), params=dict(case.get("parameters") or {}),
                status=text(case.get("status")) or "ok", error=text(case.get("error")))


def cases_of(doc):
    cases = doc.get("cases")
    if not isinstance(cases, list) or not all(isinstance(c, dict) for c in cases):
        raise InputError("no list of cases")
    return cases


def motor_of(case, meta):
    """The motor's name from the thrust model's description ("motor NAME: ...")."""
    for models in ((case.get("derived") or {}).get("models"), meta.get("models")):
        found = MOTOR_IN_MODEL.match(text((models or {}).get("thrust")))
        if found:
            return found.group(1)
    return None


def optimize(doc, meta, name, spec):
    """A point per strategy and case (a strategy is a key whose value has a status; the motor at
    its best time scale is a strategy of its own); a case without any: one point, failed."""
    points = []
    for case in cases_of(doc):
        common = case_of(case)
        keys = [k for k, v in case.items() if isinstance(v, dict) and "status" in v]
        if not keys:
            points.append(Point(**dict(common, strategy=None)))
        for key in keys:
            for strategy, s in ((key, case[key]),
                                (f"{key}_best_time_scale", case[key].get("best_time_scale"))):
                if isinstance(s, dict):
                    where = f"case {common['case']}, {strategy}.apogee_m"
                    points.append(Point(**dict(common, strategy=strategy,
                                               status=text(s.get("status")),
                                               error=text(s.get("error"))),
                                        apogee_m=number(s.get("apogee_m"), where),
                                        motor=s.get("motor") or motor_of(case, meta),
                                        time_scale=s.get("time_scale")))
    return Output("optimize", name, points, list(meta.get("swept", [])), spec, meta)


def simulate(doc, meta, name, spec):
    cases = cases_of(doc)
    if not any("series" in c for c in cases) and any("summary" in c for c in cases):
        return summary(cases, meta, name, spec)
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


def summary(cases, meta, name, spec):
    solutions = []
    for case in cases:
        for solution, values in (case.get("summary") or {"": {}}).items():
            where = f"case {case.get('case')}, summary.{solution}"
            numbers = {k: number(values.get(k), f"{where}.{k}") for k in fields.SUMMARY[1:]}
            solutions.append(Solution(**case_of(case), strategy=case.get("strategy"),
                                      solution=solution, values=numbers))
    return Output("simulate-summary", name, solutions, list(meta.get("swept", [])), spec, meta)


def curve(doc, meta, name, spec):
    curves = []
    for case in cases_of(doc):
        points = {c: [number(p.get(c), f"case {case.get('case')}, points.{c}")
                      for p in case.get("points") or []] for c in fields.CURVE}
        curves.append(Curve(**case_of(case), strategy=case.get("strategy"), points=points))
    return Output("curve", name, curves, list(meta.get("swept", [])), spec, meta)


def dispersion(doc, meta, name, spec):
    spreads = []
    for s in doc["strategies"]:
        where = f"strategies: {s.get('strategy')}"
        apogee = s.get("apogee_m") or {}
        stats = {k: number(apogee[k], f"{where}.apogee_m.{k}")
                 for k in fields.STATISTICS if k in apogee}
        spreads.append(Spread(text(s.get("strategy")), text(s.get("status")), text(s.get("error")),
                              number(s.get("nominal_apogee_m"), f"{where}.nominal_apogee_m"), stats,
                              number(s.get("failed") or 0, f"{where}.failed")))
    vary = [(v.get("path"), v.get("distribution")) for v in meta.get("vary", [])
            if isinstance(v, dict)]
    return Output("dispersion", name, spreads, [], spec, meta, vary)


def samples(lines, name, spec):
    """dispersion --samples-out as JSON Lines: each strategy's result under its own key."""
    strategies = [k for k, v in lines[0].items() if isinstance(v, dict) and k != "values"]
    series = {s: [] for s in strategies}
    for n, line in enumerate(lines, 1):
        for s in strategies:
            result = line.get(s) if isinstance(line.get(s), dict) else {}
            series[s].append(number(result.get("apogee_m"), f"line {n}: {s}.apogee_m"))
    vary = [(leaf, None) for leaf in (lines[0].get("values") or {})]
    return Output("dispersion-samples", name, [Samples(s, v) for s, v in series.items()], [],
                  spec or Spec(), {}, vary)


def size(doc, meta, name, spec):
    sizes = [Size(text(s.get("strategy")), text(s.get("status")), text(s.get("error")),
                  number(s.get("value"), f"{s.get('strategy')}.value"),
                  number(s.get("apogee_m"), f"{s.get('strategy')}.apogee_m"),
                  text(doc.get("solve_for")), number(doc.get("target_apogee_m"), "target_apogee_m"))
             for s in doc["strategies"]]
    return Output("size", name, sizes, [], spec, meta)


READERS = {"apogee.optimize": optimize, "apogee.simulate": simulate, "apogee.curve": curve,
           "apogee.dispersion": dispersion, "apogee.size": size}
