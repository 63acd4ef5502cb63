"""What the pictures take from the spec: its description (the title), the flight limits
(vehicle.max_acceleration_g, vehicle.max_dynamic_pressure_Pa, engine.max_thrust_to_weight), the
motor's name and the gravity at launch (the thrust limit is max_thrust_to_weight m_o g).

JSON outputs carry the resolved spec in meta.resolved_spec; the description is read from the spec
file meta.spec names (when it is still there). CSV has no meta: --spec FILE gives the spec (for
every input, JSON included: then it replaces the meta's). A leaf swept over cases is a list in
the spec; each case's own value is in its parameters."""

import json
import math
import os

from .errors import InputError

LIMITS = ("vehicle.max_acceleration_g", "vehicle.max_dynamic_pressure_Pa",
          "engine.max_thrust_to_weight")
STANDARD_GRAVITY_M_S2 = 9.80665    # g_0, the unit of vehicle.max_acceleration_g
EARTH_RADIUS_M = 6371000.0         # the tool's default gravity.radius_m


class Spec:
    def __init__(self, data=None, description=None, directory=None):
        self.data = data if isinstance(data, dict) else {}
        self.description = description if isinstance(description, str) else None
        self.directory = directory  # where relative paths in the spec start (the motor's file)

    def value(self, leaf, params=None):
        """The case's number at a dotted leaf (its swept value first); None when absent or swept."""
        if params and leaf in params:
            value = params[leaf]
        else:
            value = self.data
            for key in leaf.split("."):
                value = value.get(key) if isinstance(value, dict) else None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
            return None
        return float(value)

    def text(self, leaf):
        value = self.data
        for key in leaf.split("."):
            value = value.get(key) if isinstance(value, dict) else None
        return value if isinstance(value, str) else None

    def launch_gravity(self, params):
        """g at the launch site: the paper's gravity_m_s2, or the surface value moved up to the
        launch altitude by the inverse square of the radius."""
        g = self.value("gravity_m_s2", params)
        if g:
            return g
        surface = self.value("gravity.surface_m_s2", params) or STANDARD_GRAVITY_M_S2
        if self.text("gravity.model") == "inverse_square":
            radius = self.value("gravity.radius_m", params) or EARTH_RADIUS_M
            height = self.value("atmosphere.launch_altitude_m", params) or 0.0
            return surface * (radius / (radius + height)) ** 2
        return surface

    def motor(self):
        """The motor's name: a .eng file's first data line names it; else the file's stem."""
        path = self.text("engine.thrust_curve")
        if not path:
            return None
        stem = os.path.splitext(os.path.basename(path))[0]
        full = os.path.join(self.directory or "", path)
        try:
            with open(full, encoding="utf-8", errors="replace") as f:
                for line in f:
                    if line.strip() and not line.lstrip().startswith(";"):
                        return line.split()[0] if path.lower().endswith(".eng") else stem
        except OSError:
            pass
        return stem


def load_spec_file(path):
    """--spec FILE: the spec as written (sweeps as lists), its description and directory."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as e:
        raise InputError(f"--spec {path}: cannot read it ({e.strerror})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"--spec {path}: not JSON ({e})") from None
    if not isinstance(data, dict):
        raise InputError(f"--spec {path}: not a spec (a JSON object)")
    return Spec(data, data.get("description"), os.path.dirname(os.path.abspath(path)))


def spec_of_meta(meta, output_path):
    """The spec of a JSON output: meta.resolved_spec, and the description of the file meta.spec
    names (tried as given and beside the output file); the text of meta.spec when unreadable."""
    named = meta.get("spec") if isinstance(meta.get("spec"), str) else None
    description = meta.get("description")
    directory = None
    candidates = []
    if named:
        candidates.append(named)
        if output_path and not os.path.isabs(named):
            candidates.append(os.path.join(os.path.dirname(os.path.abspath(output_path)), named))
    for candidate in candidates:
        try:
            with open(candidate, encoding="utf-8") as f:
                data = json.load(f)
        except (OSError, ValueError):
            continue
        if isinstance(data, dict):
            description = description or data.get("description")
            directory = os.path.dirname(os.path.abspath(candidate))
            break
    if not isinstance(description, str):
        description = named.strip("()") if named and named != "-" else None
    return Spec(meta.get("resolved_spec"), description, directory)
