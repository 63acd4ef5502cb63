#!/usr/bin/env python3
"""Independent references for the pinned numbers of tests/regression/ (test_regression_reference.sh).

test_regression.sh proves that today's output is reproduced; this proves that today's output is
right, each number against something that does not share its error: a run at much tighter
integrator tolerances, an independent integrator written here (stdlib only), the paper model's own
closed-form / implicit / semi-analytic solvers through a different code path, published numbers
(COPS 3.0, docs/theory/goddard.md, docs/reference/models.md) and inequalities every optimum
must satisfy. Each check prints what it compared, the difference and the tolerance; every
tolerance is justified where it is set. Usage: regression_reference.py APOGEE SOURCE_ROOT (run
from anywhere).
"""
import copy
import json
import math
import os
import subprocess
import sys
import tempfile

APOGEE, ROOT = sys.argv[1], sys.argv[2]
REG = os.path.join(ROOT, "tests", "regression")
failures = 0
passes = 0


def check(name, actual, reference, tol):
    """|actual - reference| <= tol, printed either way."""
    global failures, passes
    diff = actual - reference
    good = math.isfinite(diff) and abs(diff) <= tol
    print(f"{'ok' if good else 'FAIL'}: {name}: {actual!r} vs {reference!r}: "
          f"diff {diff:.3e}, tol {tol:.3e}")
    if good:
        passes += 1
    else:
        failures += 1


def check_range(name, value, lo, hi):
    global failures, passes
    good = math.isfinite(value) and lo <= value <= hi
    print(f"{'ok' if good else 'FAIL'}: {name}: {value!r} in [{lo!r}, {hi!r}]")
    if good:
        passes += 1
    else:
        failures += 1


def pinned(case):
    with open(os.path.join(REG, case, "expected.json")) as f:
        return json.load(f)["cases"]


def spec_of(case):
    with open(os.path.join(REG, case, "spec.json")) as f:
        return json.load(f)


def run(spec, *args):
    """apogee optimize on a spec given as a dict (a temporary file) with extra arguments."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "spec.json")
        with open(path, "w") as f:
            json.dump(spec, f)
        out = subprocess.run([APOGEE, "optimize", path, "--quiet", *args],
                             capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"FAIL: apogee optimize {' '.join(args)} exited {out.returncode}: "
                         f"{out.stderr.strip()}")
    return json.loads(out.stdout)["cases"]


def err(strategy):
    return abs(strategy.get("apogee_error_estimate_m") or 0.0)


# ---------------------------------------------------------------------------------------------
# 1. Tight integrator tolerances. For every model other than the paper's, constant q and constant
# flow come from the adaptive Dormand-Prince integrator at rtol 1e-10 / atol 1e-8, and the output
# states its error as apogee_error_estimate_m (the apogee minus that of a run at tolerances /
# 100). The reference is a full re-optimisation at the tightest tolerances the spec allows
# (rtol 1e-13, atol 1e-11: 1000 x tighter, beyond the estimate's own run), whose integration error
# is ~1e-5 m. Tolerance: 3 x the pinned estimate (the estimate is itself a difference of two
# runs, so the true error may exceed it by a modest factor) + 3 x the tight run's estimate + 1e-9 x
# the apogee (the search: xtol_rel 1e-9 on ln x moves the maximised apogee only to second order,
# but the integrator makes the objective ragged at that level). The direct method (optimal) does
# not use these tolerances (fixed-step RK4); it is checked in the sections below.
TIGHT = ["--set", "solver.rtol=1e-13", "--set", "solver.atol_m=1e-11"]


def tight_check(case):
    ref = run(spec_of(case), *TIGHT)
    for p, t in zip(pinned(case), ref):
        for s in ("constant_q", "constant_mdot"):
            a, b = p[s]["apogee_m"], t[s]["apogee_m"]
            check(f"{case} case {p['case']} {s}.apogee_m vs rtol 1e-13 run", a, b,
                  3 * err(p[s]) + 3 * err(t[s]) + 1e-9 * abs(b))
    return ref


# 2. Inequalities of an optimum: the optimal program (direct method) maximises over all mass-flow
# programs, and a constant flow is one of them, so (thrust unbounded) it must reach at least the
# constant-flow and constant-q apogees, up to both sides' stated integration errors.
def optimum_beats(case, name, p, strategies=("constant_q", "constant_mdot")):
    for s in strategies:
        slack = 3 * (err(p["optimal"]) + err(p[s]))
        check_range(f"{case} {name}: optimal.apogee_m - {s}.apogee_m (>= -3 x errors)",
                    p["optimal"]["apogee_m"] - p[s]["apogee_m"], -slack, math.inf)


def program_propellant(case, p):
    o = p["optimal"]
    prop = p["derived"]["propellant_mass_kg"]
    if o["method"] == "direct":
        prog = o["program"]
        burnt = sum(d * q for d, q in zip(prog["duration_s"], prog["mass_flow_kg_s"]))
        # The transcription spends exactly the propellant by construction (round-off only).
        check(f"{case} case {p['case']}: sum(duration x mass flow) of the program vs propellant",
              burnt, prop, 1e-9 * prop)
        return
    # The indirect solution: each phase's propellant is the mass it starts with minus the mass
    # it ends with; burnout is located at m = m_r by TOMS 748 (50 bits) on an interpolant of
    # rtol 1e-10, so 1e-9 of the propellant covers it.
    burnt = sum(ph["propellant_kg"] for ph in o["phases"])
    check(f"{case} case {p['case']}: propellant of the optimal program's phases vs propellant",
          burnt, prop, 1e-9 * prop)


# ---------------------------------------------------------------------------------------------
# 3. An independent integrator (the exponential atmosphere, constant g: simple enough to write
# here from the spec alone). Classical RK4 written from scratch, with the phases in the variable
# that removes the events: constant flow in time (burn time m_p / mdot is known), constant q in the
# mass (dt/dm = -c / T, T = m g + K(h) q^2, so burnout is m = m_r exactly), the optimal program
# per segment in time (the mass is linear in t), the coast in the velocity from v_r to 0
# (dh/dv = v / a, a = -K(h) v^2 / m_r - g), so the apogee needs no event location. Each flight is
# done with n and 2n steps a phase; the difference (x 16/15, RK4) is its own error and goes into
# the tolerance.
def exponential_model(spec):
    e, a, v = spec["engine"], spec["atmosphere"], spec["vehicle"]
    gam, r_gas = e.get("gamma", 1.4), e.get("gas_constant_J_kgK", 287.05)
    p_c, p_a = e["chamber_pressure_atm"] * 101325.0, a["pressure_atm"] * 101325.0
    # Ideal expansion to the launch pressure (the paper's jet, held constant).
    c = math.sqrt(2 * gam / (gam - 1) * r_gas * e["chamber_temperature_K"]
                  * (1 - (p_a / p_c) ** ((gam - 1) / gam)))
    rho0 = p_a / (a.get("gas_constant_J_kgK", 287.05) * a["temperature_K"])
    k0 = 0.5 * v["drag_coefficient"] * rho0 * math.pi * v["diameter_m"] ** 2 / 4
    return {"c": c, "k0": k0, "H": a["scale_height_m"], "g": spec.get("gravity_m_s2", 9.80665)}


def rk4(f, y, x0, x1, n):
    h = (x1 - x0) / n
    x = x0
    for _ in range(n):
        k1 = f(x, y)
        k2 = f(x + h / 2, [yi + h / 2 * ki for yi, ki in zip(y, k1)])
        k3 = f(x + h / 2, [yi + h / 2 * ki for yi, ki in zip(y, k2)])
        k4 = f(x + h, [yi + h * ki for yi, ki in zip(y, k3)])
        y = [yi + h / 6 * (a + 2 * b + 2 * c + d) for yi, a, b, c, d in zip(y, k1, k2, k3, k4)]
        x += h
    return y


def fly(model, m_o, m_r, strategy, n):
    """(burn time, burnout v, burnout h, apogee) of one strategy, RK4 with n steps a phase."""
    c, k0, H, g = model["c"], model["k0"], model["H"], model["g"]
    K = lambda h: k0 * math.exp(-h / H)
    kind, x = strategy
    if kind == "mdot":  # y = (h, v), mass m_o - mdot t
        mdot = x
        burn = rk4(lambda t, y: [y[1], (mdot * c - K(y[0]) * y[1] * abs(y[1])) / (m_o - mdot * t) - g],
                   [0.0, 0.0], 0.0, (m_o - m_r) / mdot, n)
        t_r, h_r, v_r = (m_o - m_r) / mdot, burn[0], burn[1]
    elif kind == "q":  # independent variable m from m_o down to m_r; y = (t, h, v)
        q = x

        def rhs(m, y):
            k = K(y[1])
            dt_dm = -c / (m * g + k * q * q)
            return [dt_dm, y[2] * dt_dm, (k * q * q - k * y[2] * abs(y[2])) / m * dt_dm]

        t_r, h_r, v_r = rk4(rhs, [0.0, 0.0, 0.0], m_o, m_r, n)
    elif kind == "singular":  # the indirect program, written here from docs/theory/goddard.md
        t_r, h_r, v_r = singular_flight(model, m_o, m_r, n)
    else:  # the direct program: segments (duration, mass flow); y = (h, v)
        y, m, t_r = [0.0, 0.0], m_o, 0.0
        for d, mdot in zip(*x):
            if d <= 0.0:
                continue
            m_start = m
            y = rk4(lambda t, s: [s[1], (mdot * c - K(s[0]) * s[1] * abs(s[1])) / (m_start - mdot * t) - g],
                    y, 0.0, d, n)
            m, t_r = m_start - mdot * d, t_r + d
        h_r, v_r = y
    # Coast in v from v_r to 0: y = (h, t).
    coast = rk4(lambda v, y: [v / (-K(y[0]) * v * v / m_r - g), 1.0 / (-K(y[0]) * v * v / m_r - g)],
                [h_r, 0.0], v_r, 0.0, n)
    return t_r, v_r, h_r, coast[0]


def singular_flight(model, m_o, m_r, n):
    """The unbounded optimal program in the exponential atmosphere, constant g and c: an impulse
    onto the singular surface S = m g - K(h) v^2 (1 + v/c) = 0 (docs/theory/goddard.md, Eq. G1 with
    c_h = 0), then the arc with the mass flow that keeps dS/dt = 0 (Eq. G2), written with the
    analytic partials of K = k0 exp(-h/H): S_h = K v^2 (1 + v/c) / H, S_v = -2 K v - 3 K v^2 / c,
    S_m = g. The impulse velocity v0 solves m_o g exp(-v0/c) = k0 v0^2 (1 + v0/c) (bisection);
    the arc is integrated in the mass m from m_1 to m_r (y = (t, h, v), dt/dm = -1/mdot), so
    burnout needs no event. Returns (t_r, h_r, v_r)."""
    c, k0, H, g = model["c"], model["k0"], model["H"], model["g"]
    lo, hi = 0.0, c * math.log(m_o / m_r)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if m_o * g * math.exp(-mid / c) - k0 * mid * mid * (1 + mid / c) > 0:
            lo = mid
        else:
            hi = mid
    v0 = 0.5 * (lo + hi)
    m_1 = m_o * math.exp(-v0 / c)

    def rhs(m, y):
        t, h, v = y
        K = k0 * math.exp(-h / H)
        D = K * v * v
        s_h, s_v, s_m = K * v * v * (1 + v / c) / H, -2 * K * v - 3 * K * v * v / c, g
        mdot = (s_v * (D + m * g) / m - s_h * v) / (s_v * c / m - s_m)
        dt_dm = -1.0 / mdot
        return [dt_dm, v * dt_dm, ((mdot * c - D) / m - g) * dt_dm]

    t_r, h_r, v_r = rk4(rhs, [0.0, 0.0, v0], m_1, m_r, n)
    return t_r, h_r, v_r


def independent_flight_check(case):
    spec = spec_of(case)
    model = exponential_model(spec)
    for p in pinned(case):
        dv = p["derived"]
        check(f"{case} case {p['case']}: jet velocity from the chamber state (Sutton Eq. 3-16)",
              dv["jet_velocity_m_s"], model["c"], 1e-9 * model["c"])
        check(f"{case} case {p['case']}: drag constant K at launch from p/(R T)",
              dv["drag_constant_kg_m"], model["k0"], 1e-12 * model["k0"])
        m_o, m_r = dv["launch_mass_kg"], dv["dry_mass_kg"]
        assert p["optimal"]["method"] == "indirect", p["optimal"]["method"]
        for s, strat in (("constant_q", ("q", p["constant_q"]["q_m_s"])),
                         ("constant_mdot", ("mdot", p["constant_mdot"]["mass_flow_kg_s"])),
                         ("optimal", ("singular", None))):
            n = 4000  # per phase
            coarse, fine = fly(model, m_o, m_r, strat, n), fly(model, m_o, m_r, strat, 2 * n)
            own = [abs(f - c) * 16 / 15 for f, c in zip(fine, coarse)]
            pin = p[s]
            names = ("burn_time_s", "burnout_velocity_m_s", "burnout_altitude_m", "apogee_m")
            for i, key in enumerate(names):
                # The pinned flight's integration error is stated for the apogee only; the burn
                # quantities are located by TOMS 748 to 50 bits on an interpolant of rtol 1e-10
                # accuracy, so 1e-8 relative covers them; the apogee gets 3 x its stated error.
                # The optimal program here is computed from the conditions with analytic
                # partials, the code's with finite differences (Eq. G2 to ~1e-9): the program
                # differs to that order and the apogee, stationary in it, far less.
                tol = (3 * err(pin) if key == "apogee_m" else 1e-8 * abs(fine[i])) \
                    + 3 * own[i] + 1e-9 * abs(fine[i])
                check(f"{case} case {p['case']} {s}.{key} vs independent RK4 (2 x {n} steps)",
                      pin[key], fine[i], tol)


# ---------------------------------------------------------------------------------------------
# 4. Cross-path: the exponential atmosphere with an enormous scale height is the paper's constant
# air (density changes by h / H < 1e-13 over the flight; the drag's whole effect on the apogee
# is < 1e6 m, so < 1e-7 m), but it is flown by the general path (adaptive integrator, NLopt on
# the adaptive apogee, direct method), while the paper's case is pinned from the closed form +
# Gauss-Legendre quadrature, the implicit scheme and the semi-analytic Goddard solution. The two must agree:
#  - constant q: the general apogee against the paper's apogee with the 30-node quadrature
#    (apogee_m - apogee_error_estimate_m; the estimate is A_20 - A_30, and A_30 is exact to
#    round-off), tolerance 3 x the general error estimate + 0.1 x the paper's + 1e-7 m (scale
#    height) + 1e-9 relative (the searches);
#  - constant flow: the general apogee against the paper's apogee_extrapolated_m (Richardson from
#    N = 100 and 50 removes the N^-2 term; the remainder is of order 1/N = 1 % of it), tolerance
#    3 x the general estimate + 0.01 x the paper's estimate + the same;
#  - optimal (indirect, the default): the same optimum as the semi-analytic one, both exact, so
#    equal within 3 x the indirect's error estimate + 1e-9 relative (the finite-difference
#    partials of Eq. G2 move the program to ~1e-9, the apogee to second order) + 1e-7 m;
#  - optimal, direct method (run as optimal.direct_check): gap = semi-analytic - direct (12
#    segments). The direct program is a restriction of the continuous one, so the gap is >= 0 up
#    to the direct flight's integration error, and docs/theory/goddard.md measured it falling
#    monotonically with N: 1.029 / 3.664 m at N = 8 and 0.0503 / 0.181 m at N = 16 for r = 4 / 6
#    (bounded r = 6, 5 m_o g: 3.08 and 0.152 m), so N = 12 must lie between (an optimiser
#    stopping early could only widen the gap, but not beyond N=8's).
HUGE_H = 1e18
GAPS = {  # docs/theory/goddard.md: (gap at N = 16, gap at N = 8), metres
    (4.0, None): (5.03e-2, 1.029), (6.0, None): (0.181, 3.664), (8.0, None): (0.373, 7.465),
    (6.0, 5.0): (0.152, 3.08)}


def cross_path(name, general, paper, bound=None):
    for g, p in zip(general, paper):
        r = p["derived"]["mass_ratio"]
        check(f"{name} r={r}: mass ratio of the paired cases", g["derived"]["mass_ratio"], r, 0)
        for key in ("jet_velocity_m_s", "drag_constant_kg_m"):
            check(f"{name} r={r}: derived.{key}, general vs paper", g["derived"][key],
                  p["derived"][key], 1e-12 * abs(p["derived"][key]))
        a, b = g["constant_q"], p["constant_q"]
        ref = b["apogee_m"] - b["apogee_error_estimate_m"]
        check(f"{name} r={r}: constant_q.apogee_m, exponential H={HUGE_H:g} vs paper's 30-node quadrature",
              a["apogee_m"], ref, 3 * err(a) + 0.1 * err(b) + 1e-7 + 1e-9 * ref)
        a, b = g["constant_mdot"], p["constant_mdot"]
        ref = b["apogee_extrapolated_m"]
        check(f"{name} r={r}: constant_mdot.apogee_m, exponential H={HUGE_H:g} vs paper's extrapolated implicit scheme",
              a["apogee_m"], ref, 3 * err(a) + 0.01 * err(b) + 1e-7 + 1e-9 * ref)
        exact = p["optimal"]["apogee_m"]
        check(f"{name} r={r}: optimal.apogee_m (indirect) vs the semi-analytic optimum",
              g["optimal"]["apogee_m"], exact, 3 * err(g["optimal"]) + 1e-9 * exact + 1e-7)
        check(f"{name} r={r}: optimal.structure (indirect) vs the semi-analytic one",
              float(g["optimal"]["structure"] == p["optimal"]["structure"]), 1.0, 0)
        lo, hi = GAPS[(r, bound)]
        d = g["optimal"]["direct_check"]
        slack = 3 * abs(d["apogee_error_estimate_m"]) + 1e-7
        check_range(f"{name} r={r}: optimal gap semi-analytic - direct (N = 12) within docs' N = 16 ... 8 gaps",
                    exact - d["apogee_m"], lo - slack, hi + slack)


def as_huge_exponential(spec):
    s = copy.deepcopy(spec)
    s["atmosphere"]["model"] = "exponential"
    s["atmosphere"]["scale_height_m"] = HUGE_H
    s.setdefault("solver", {}).update({"rtol": 1e-10, "atol_m": 1e-8})
    s["solver"].pop("intervals", None)
    return s


# =============================================================================================
print("== us1976: U.S. 1976 + inverse-square gravity, r = 4")
us = pinned("us1976")
tight_check("us1976")
optimum_beats("us1976", "case 0", us[0])
program_propellant("us1976", us[0])
# docs/reference/models.md, "The paper's vehicle in real air" (printed to the metre: 0.5 m).
for s, v in (("constant_q", 159499), ("constant_mdot", 189137), ("optimal", 208374)):
    check(f"us1976 {s}.apogee_m vs docs/reference/models.md", us[0][s]["apogee_m"], v, 0.5)

print("== exponential: H = 7200 m, r = 4, 6")
exp_cases = pinned("exponential")
tight_check("exponential")
for p in exp_cases:
    optimum_beats("exponential", f"case {p['case']}", p)
    program_propellant("exponential", p)
independent_flight_check("exponential")
print(f"== exponential with H = {HUGE_H:g} m against the paper's case (paper/expected.json)")
paper = pinned("paper")
general = run(as_huge_exponential(spec_of("exponential")), "--optimal-method", "both")
cross_path("exponential~paper", general, [p for p in paper if p["derived"]["mass_ratio"] in (4, 6)])

print("== cd_mach_nozzle: Cd(Mach), nozzle p_e = 0.3 atm, launch at 1500 m (U.S. 1976)")
cdm = pinned("cd_mach_nozzle")
tight_check("cd_mach_nozzle")
optimum_beats("cd_mach_nozzle", "case 0", cdm[0])
program_propellant("cd_mach_nozzle", cdm[0])
# The optimal program from the necessary conditions across the table's kinks (docs/theory/goddard.md,
# "Cd(Mach) tables": a jump across Mach 1.2, a hold at Mach 3), against a second method that
# knows nothing of kinks: the 12-segment direct method (from the launch model's program, as
# `--optimal-method direct` starts it) is a restriction of the continuous problem, so it lies
# below the indirect optimum, never above it by more than the stated integration errors; its
# gap at N = 12 is 2.1e-4 of the apogee (docs/theory/goddard.md: 2.5e-6 at N = 24, 3.8e-7 at 48, in
# DirectGeneral.MachHoldsOfACdMachTableAgreeWithTheDirectMethod), so 1e-3 bounds it.
check("cd_mach_nozzle optimal.structure: impulse, arc, jump, arc, Mach hold, arc, coast",
      float(cdm[0]["optimal"]["structure"] == "impulse_arc_impulse_arc_mach_hold_arc_coast"), 1.0, 0)
# The tolerances / 100 run (rtol 1e-12): at rtol 1e-13 the arc of this nozzle exceeds the
# solver's 200000 steps near the 20 km layer and the case falls back to the direct method (so it
# does with a constant Cd: the nozzle's c(h), not the table).
cdm_fine = run(spec_of("cd_mach_nozzle"), "--set", "solver.rtol=1e-12", "--set",
               "solver.atol_m=1e-10")[0]["optimal"]
check("cd_mach_nozzle optimal.method of the rtol 1e-12 run is indirect",
      float(cdm_fine["method"] == "indirect"), 1.0, 0)
check("cd_mach_nozzle optimal.apogee_m vs rtol 1e-12 run", cdm[0]["optimal"]["apogee_m"],
      cdm_fine["apogee_m"],
      3 * err(cdm[0]["optimal"]) + 3 * err(cdm_fine) + 1e-9 * cdm[0]["optimal"]["apogee_m"])
cdm_direct = run(spec_of("cd_mach_nozzle"), "--optimal-method", "direct")[0]["optimal"]
h_opt = cdm[0]["optimal"]["apogee_m"]
check_range("cd_mach_nozzle: (indirect - 12-segment direct) / indirect, in [-3 x errors, 1e-3]",
            (h_opt - cdm_direct["apogee_m"]) / h_opt,
            -3 * (err(cdm[0]["optimal"]) + err(cdm_direct)) / h_opt, 1e-3)

print("== goddard_cops: the COPS 3.0 Goddard rocket")
cops = pinned("goddard_cops")[0]
# COPS 3.0 publishes h_f = 1.01283 (six figures: rounding 5e-6) and its discretisations spread by
# 4.4e-6 (nh = 100 ... 400): 1e-5, as tests/cli/test_goddard_benchmark.sh.
check("goddard_cops optimal final height 1 + apogee_m vs COPS 3.0's 1.01283",
      1 + cops["optimal"]["apogee_m"], 1.01283, 1e-5)
# docs/theory/goddard.md: the direct method gives 1.0128369152 ... 1.0128369176 for N = 8 ... 64 (a
# spread of 2.4e-9); N = 12 with the CLI's looser optimiser settings (xtol_rel 1e-6): 1e-7.
check("goddard_cops optimal final height vs docs/theory/goddard.md's converged 1.0128369 (N = 8 ... 64)",
      1 + cops["optimal"]["apogee_m"], 1.0128369165, 1e-7)
check("goddard_cops: the mass-flow bound T_max / c = 3.5 / 0.5", cops["optimal"]["max_mass_flow_kg_s"],
      7.0, 1e-12)
# The structure COPS's solutions show (Bryson 1999): full thrust, singular arc, coast; the arc's
# thrust starts within the bound (T_s <= T_max where the boost meets the surface).
check("goddard_cops optimal.structure is full thrust, arc, coast",
      float(cops["optimal"]["structure"] == "full_thrust_arc_coast"), 1.0, 0)
check_range("goddard_cops: arc thrust at its start / T_max", cops["optimal"]["arc_thrust_start_N"] / 3.5,
            0.0, 1 + 1e-9)
program_propellant("goddard_cops", cops)
tight_check("goddard_cops")

print("== thrust_bounded_paper: paper model, r = 6, T_max = 5 m_o g (semi-analytic)")
tbp = pinned("thrust_bounded_paper")[0]
# docs/theory/goddard.md, bounded table (printed to 0.1 m and 5 digits): 57654.5 m, 0.98454 of the
# unbounded optimum (whose pinned value is in paper/expected.json, r = 6).
check("thrust_bounded_paper optimal.apogee_m vs docs/theory/goddard.md's 57654.5",
      tbp["optimal"]["apogee_m"], 57654.5, 0.05)
unb = [p for p in paper if p["derived"]["mass_ratio"] == 6][0]
check("thrust_bounded_paper optimal / unbounded optimal (paper r = 6) vs docs' 0.98454",
      tbp["optimal"]["apogee_m"] / unb["optimal"]["apogee_m"], 0.98454, 5e-6)
check("thrust_bounded_paper max_thrust_N = 5 m_o g",
      tbp["optimal"]["max_thrust_N"], 5 * tbp["derived"]["launch_mass_kg"] * 9.80665, 1e-9)


def bounded_simple_checks(name, bounded, free, ratio):
    """The thrust bound applies to every strategy: a strategy whose unbounded optimum keeps
    within it is unchanged; one that breaks it flies the burn on the bound. For constant q the
    launch thrust m_o g + K q^2 is the peak (the mass only falls), so the bounded q is
    sqrt((T_max - m_o g) / K) in closed form, K and g at launch; for constant flow the thrust
    mdot c is constant, so the bounded flow is T_max / c (constant jet here)."""
    d = bounded["derived"]
    t_max = ratio * d["launch_mass_kg"] * 9.80665
    for s in ("constant_q", "constant_mdot"):
        peak = free[s]["loads"]["max_thrust_N"]
        if peak <= t_max * (1 + 1e-9):
            check(f"{name} {s}: within the bound, the unbounded optimum",
                  bounded[s]["apogee_m"], free[s]["apogee_m"], 1e-12 * free[s]["apogee_m"])
            continue
        assert bounded[s]["limits"]["active"] == "engine.max_thrust_to_weight", bounded[s]
        check(f"{name} {s}: the peak thrust on the bound", bounded[s]["loads"]["max_thrust_N"],
              t_max, 1e-9 * t_max)
        if s == "constant_q":
            q = math.sqrt((t_max - d["launch_mass_kg"] * 9.80665) / d["drag_constant_kg_m"])
            check(f"{name} constant_q: q on the bound, sqrt((T_max - m_o g) / K)",
                  bounded[s]["q_m_s"], q, 1e-9 * q)
        else:
            mdot = t_max / d["jet_velocity_m_s"]
            check(f"{name} constant_mdot: the flow on the bound, T_max / c",
                  bounded[s]["mass_flow_kg_s"], mdot, 1e-9 * mdot)
        check_range(f"{name} {s}: the bound costs apogee", bounded[s]["apogee_m"], 0.0,
                    free[s]["apogee_m"])


bounded_simple_checks("thrust_bounded_paper", tbp, unb, 5.0)
print(f"== thrust_bounded_paper by the general path (exponential, H = {HUGE_H:g} m)")
cross_path("thrust_bounded_paper~general",
           run(as_huge_exponential(spec_of("thrust_bounded_paper")), "--optimal-method", "both"),
           [tbp], bound=5.0)

print("== thrust_bounded_us1976: U.S. 1976, r = 4, T_max = 3 m_o g (indirect)")
tbu = pinned("thrust_bounded_us1976")[0]
bounded_simple_checks("thrust_bounded_us1976", tbu, us[0], 3.0)


def bounded_program_checks(name, p, ratio):
    c0 = p["derived"]["jet_velocity_m_s"]  # constant here (the paper's jet)
    mdot_max = ratio * p["derived"]["launch_mass_kg"] * 9.80665 / c0
    check(f"{name} max_mass_flow_kg_s = {ratio} m_o g / c", p["optimal"]["max_mass_flow_kg_s"],
          mdot_max, 1e-12 * mdot_max)
    o = p["optimal"]
    if o["singular_arc"]:  # the arc's thrust within the bound at both ends
        for end in ("arc_thrust_start_N", "arc_thrust_end_N"):
            check_range(f"{name}: {end} / T_max", o[end] / (mdot_max * c0), 0.0, 1 + 1e-9)
    program_propellant(name, p)
    # Bounding the thrust can only lower the optimum: below the unbounded us1976 optimum.
    slack = 3 * (err(p["optimal"]) + err(us[0]["optimal"]))
    check_range(f"{name}: unbounded optimal - bounded optimal (>= -3 x errors)",
                us[0]["optimal"]["apogee_m"] - p["optimal"]["apogee_m"], -slack, math.inf)
    return mdot_max


mdot_max = bounded_program_checks("thrust_bounded_us1976", tbu, 3)
# The unbounded constant-flow optimum needs less than the bound, so it is a feasible program of
# the bounded problem: the bounded optimum must beat it.
check_range("thrust_bounded_us1976: constant_mdot's optimum flow is within the bound",
            tbu["constant_mdot"]["mass_flow_kg_s"], 0.0, mdot_max)
optimum_beats("thrust_bounded_us1976", "case 0", tbu, ("constant_mdot",))

# A sharper, two-sided reference at a bound of 2 launch weights (not pinned; run here): there the
# unbounded constant-flow optimum (2.7 weights) is infeasible and the optimal program is full
# thrust throughout (every burning segment at the bound), i.e. the constant flow at the bound.
# So the optimal program must reproduce the best constant flow within the bound (adaptive
# integrator, a search limited to the bound) to within both stated errors, from both sides.
spec2 = spec_of("thrust_bounded_us1976")
spec2["engine"]["max_thrust_to_weight"] = 2
lo = 1.001 * tbu["derived"]["liftoff_mass_flow_kg_s"]
mdot2 = 2 * tbu["derived"]["launch_mass_kg"] * 9.80665 / tbu["derived"]["jet_velocity_m_s"]
b2 = run(spec2, "--mass-flow-bounds", f"{lo!r}:{mdot2!r}")[0]
bounded_program_checks("bound 2", b2, 2)
check("bound 2: optimal.structure is full thrust throughout, then the coast",
      float(b2["optimal"]["structure"] == "full_thrust_coast"), 1.0, 0)
check("bound 2: the limited constant-flow search sits on the bound", b2["constant_mdot"]["mass_flow_kg_s"],
      mdot2, 1e-6 * mdot2)
check("bound 2: optimal.apogee_m (indirect) vs the constant flow at the bound (adaptive)",
      b2["optimal"]["apogee_m"], b2["constant_mdot"]["apogee_m"],
      3 * (err(b2["optimal"]) + err(b2["constant_mdot"])))

print("== max_q_us1976: U.S. 1976, r = 4, q_max = 50 kPa (indirect: impulse, max-q arc, arc, coast)")
mq = pinned("max_q_us1976")[0]
Q_MAX = 50000.0
for s in ("constant_q", "constant_mdot"):
    # Both unconstrained optima pass 50 kPa (us1976/: 230 and 89 kPa), so each flies the burn
    # nearest to it whose peak is on the limit (a root: to its tolerance, within the 1e-5 slack).
    check(f"max_q_us1976 {s}: the limit binds",
          float(mq[s]["limits"]["active"] == "vehicle.max_dynamic_pressure_Pa"), 1.0, 0)
    check_range(f"max_q_us1976 {s}: peak q / q_max", mq[s]["loads"]["max_dynamic_pressure_Pa"] / Q_MAX,
                1 - 1e-6, 1 + 1e-5)
    check_range(f"max_q_us1976 {s}: the limit costs apogee", mq[s]["apogee_m"], 0.0, us[0][s]["apogee_m"])
o = mq["optimal"]
check("max_q_us1976 optimal.structure is impulse, max-q arc, singular arc, coast",
      float(o["structure"] == "impulse_max_q_arc_coast"), 1.0, 0)
check_range("max_q_us1976 optimal: peak q / q_max (the boundary arc holds it, 1e-6)",
            o["loads"]["max_dynamic_pressure_Pa"] / Q_MAX, 1 - 1e-6, 1 + 1e-6)
# The impulse ends on the limit at sea level: v_l = sqrt(2 q_max / rho_0) with the standard's
# rho_0 = P_0 / (R T_0), R = R* / M_0 = 8314.32 / 28.9644 J/(kg K), and burns m_o (1 - exp(-v_l / c))
# (the rocket equation). Tolerance 1e-9: the model's constants are the standard's.
rho_0 = 101325.0 / (8314.32 / 28.9644 * 288.15)
v_l = math.sqrt(2 * Q_MAX / rho_0)
check("max_q_us1976 optimal: the impulse's end speed, sqrt(2 q_max / rho_0)",
      o["boost_end_velocity_m_s"], v_l, 1e-9 * v_l)
m_imp = mq["derived"]["launch_mass_kg"] * (1 - math.exp(-v_l / mq["derived"]["jet_velocity_m_s"]))
check("max_q_us1976 optimal: the impulse's propellant, m_o (1 - exp(-v_l / c))",
      o["impulse_propellant_kg"], m_imp, 1e-9 * m_imp)
program_propellant("max_q_us1976", mq)
# Every limited strategy flies a feasible program of the limited problem, and the limit can only
# lower the optimum: constant q, constant flow <= the limited optimum <= the unlimited one.
optimum_beats("max_q_us1976", "case 0", mq)
slack = 3 * (err(o) + err(us[0]["optimal"]))
check_range("max_q_us1976: unlimited optimal - limited optimal (>= -3 x errors)",
            us[0]["optimal"]["apogee_m"] - o["apogee_m"], -slack, math.inf)

print(f"{passes} passed, {failures} failed")
sys.exit(1 if failures else 0)
