"""The words on the pictures: a strategy's name, a spec leaf's name and unit (read from its
unit-suffixed key), a value with its unit, and the label of a case's swept values."""

import math

# A strategy's JSON name (the outputs' "strategy") as the pictures say it; a name not listed
# (a strategy added later) is drawn with its underscores as spaces.
STRATEGY_NAMES = {
    "constant_q": "constant q",
    "constant_mdot": "constant mass flow",
    "optimal": "optimal program",
    "thrust_curve": "thrust curve",
    "thrust_curve_best_time_scale": "thrust curve, best time scale",
}

# Unit suffixes of the spec's and the outputs' keys, the longest first (docs/reference/spec.md).
UNIT_SUFFIXES = [
    ("_J_kgK", "J/(kg K)"), ("_kg_m3", "kg/m³"), ("_m_s2", "m/s²"), ("_kg_s", "kg/s"),
    ("_kg_m", "kg/m"), ("_m_s", "m/s"), ("_percent", "%"), ("_atm", "atm"), ("_Pa", "Pa"),
    ("_Ns", "N s"), ("_kg", "kg"), ("_K", "K"), ("_N", "N"), ("_m", "m"), ("_s", "s"), ("_g", "g"),
]


def strategy_name(strategy):
    if strategy is None:
        return "every strategy"
    return STRATEGY_NAMES.get(strategy, str(strategy).replace("_", " "))


def split_unit(leaf):
    """('dry mass', 'kg') for 'vehicle.dry_mass_kg'; the unit is '' for a plain number."""
    key = leaf.split(".")[-1]
    for suffix, unit in UNIT_SUFFIXES:
        if key.endswith(suffix) and len(key) > len(suffix):
            return key[: -len(suffix)].replace("_", " "), unit
    return key.replace("_", " "), ""


def leaf_axis_label(leaf):
    """'Dry mass, vehicle.dry_mass_kg (kg)'; 'Mass ratio, vehicle.mass_ratio (-)'."""
    name, unit = split_unit(leaf)
    return f"{name[:1].upper()}{name[1:]}, {leaf} ({unit or '-'})"


def number(value):
    """A value as a short text: 4, 0.25, 1.5e+05; text values as they are."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return str(value)
    if math.isnan(value):
        return "none"
    return f"{value:g}"


def leaf_value(leaf, value):
    """'dry mass = 5 kg' for ('vehicle.dry_mass_kg', 5)."""
    name, unit = split_unit(leaf)
    return f"{name} = {number(value)}" + (f" {unit}" if unit and unit != "%" else unit)


def case_label(params):
    """The swept values of a case, e.g. 'mass ratio = 4, diameter = 0.3 m'; '' when none."""
    return ", ".join(leaf_value(leaf, value) for leaf, value in params.items())


def shorten(text, limit=80):
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def title_of(outputs):
    """A picture's title: the specs' descriptions (each once), else the files' names."""
    return "; ".join(dict.fromkeys(o.spec.description or o.name for o in outputs))
