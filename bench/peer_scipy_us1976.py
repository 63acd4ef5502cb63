#!/usr/bin/python3
"""The real-air peer: apogee's three optima written the way an engineer would in Python with SciPy.

Vertical ascent of a 200 kg (dry) rocket, d = 0.3 m, Cd = 0.9, exhaust velocity c = 1917.226 m/s
(ideal expansion 2500 K, 100 atm -> 1 atm, gamma 1.4), inverse-square gravity and the U.S. Standard
Atmosphere 1976.  State (h, v, m):  dh/dt = v,  m dv/dt = mdot c - D - m g(h),  dm/dt = -mdot.
For each mass ratio on the command line:
  1. constant q (thrust m g + K(h) q^2, burn to m = m_r, coast to v = 0), best q by bounded Brent;
  2. constant mass flow, best mass flow by bounded Brent;
  3. the Goddard optimum: impulse onto the singular surface m g = K v^2 (1 + v/c), then the
     feedback mass flow that keeps dS/dt = 0 until m = m_r, then coast.  No search.
Atmosphere: the 1976 layer equations to 86 km geometric (84.852 km geopotential); above that,
log-linear interpolation of the standard's tabulated densities at 90, 95, 100, 110, ... 1000 km (the
86 km node is the layer equations' value, so rho is continuous).  drho/dh is analytic in every piece,
and the integration restarts at each piece's edge (using that piece's formula throughout a segment),
so the steps never straddle a kink in rho'(h): this takes the apogee's integration noise from ~1e-3 m
to ~1e-5 m and makes the search functions smooth.  --exp swaps the table for an isothermal decay
from 86 km (scale height R* T / (M0 g0) = 5.47 km, T = 186.946 K); it raises the apogees ~1e-7-3e-7.
Tolerances: solve_ivp DOP853 rtol 1e-11 / atol 1e-9 (1e-13 changes apogees by < 1e-4 m), events for
burnout, apogee and atmosphere edges; minimize_scalar bounded, xatol 1e-9 x upper bound.
Accuracy observed against apogee's (0.01-m-rounded) values: constant q and optimal within the
rounding (<= 2e-8 relative); constant mdot 2e-8 (r=4) to 4e-8 (r=8) below them.  The optimal q is
ill-conditioned (flat apogee), agreeing only to ~2e-5 relative.
Prints one JSON line: the seconds per case and the optima.
"""
import bisect
import json
import math
import sys
import time

from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

G0 = 9.80665
RE = 6371000.0                              # gravity radius
M_R = 200.0
S_CD = math.pi * 0.3 ** 2 / 4.0 * 0.9       # S * Cd
GAMMA, R_GAS, T_C = 1.4, 287.05, 2500.0
C = math.sqrt(2 * GAMMA / (GAMMA - 1) * R_GAS * T_C * (1 - (1 / 100) ** ((GAMMA - 1) / GAMMA)))
RTOL, ATOL = 1e-11, 1e-9

# --- U.S. Standard Atmosphere 1976 -------------------------------------------------------------
R0 = 6356766.0
M0, R_STAR = 28.9644, 8314.32
GMR = G0 * M0 / R_STAR                      # K per m of geopotential
H_B = [0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0]
L_B = [-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002]
T_B, P_B = [288.15], [101325.0]
for i, L in enumerate(L_B):                 # base temperatures and pressures of each layer
    dH = H_B[i + 1] - H_B[i]
    T_B.append(T_B[i] + L * dH)
    P_B.append(P_B[i] * (math.exp(-GMR * dH / T_B[i]) if L == 0 else (T_B[i + 1] / T_B[i]) ** (-GMR / L)))


def _layer(i, h):
    """rho and drho/dh from layer i's equations (extended analytically past its edges)."""
    H = R0 * h / (R0 + h)
    L, T0, p0 = L_B[i], T_B[i], P_B[i]
    T = T0 + L * (H - H_B[i])
    p = p0 * math.exp(-GMR * (H - H_B[i]) / T0) if L == 0 else p0 * (T / T0) ** (-GMR / L)
    rho = p * M0 / (R_STAR * T)
    return rho, -rho * (GMR + L) / T * (R0 / (R0 + h)) ** 2


H86 = 86000.0
RHO86 = _layer(6, H86)[0]
# 1976 tabulated densities (kg/m^3) above 86 km, geometric altitude in km
TAB = [(86, RHO86), (90, 3.416e-6), (95, 1.393e-6), (100, 5.604e-7), (110, 9.708e-8), (120, 2.222e-8),
       (130, 8.152e-9), (140, 3.831e-9), (150, 2.076e-9), (160, 1.233e-9), (180, 5.194e-10),
       (200, 2.541e-10), (250, 6.073e-11), (300, 1.916e-11), (400, 2.803e-12), (500, 5.215e-13),
       (600, 1.137e-13), (700, 3.070e-14), (800, 1.136e-14), (900, 5.759e-15), (1000, 3.561e-15)]
EXP_SCALE = R_STAR * T_B[-1] / (M0 * G0)     # isothermal scale height at 86 km, 5.47 km


def _loglin(h0, rho0, slope):
    return lambda h: (rho0 * math.exp(slope * (h - h0)), slope * rho0 * math.exp(slope * (h - h0)))


# The atmosphere as smooth pieces: (lower edge, rho_drho); the integrator restarts at every edge
# and uses one piece's formula per segment, so it never steps across a kink in rho'(h).
PIECES = [(R0 * Hb / (R0 - Hb), (lambda h, i=i: _layer(i, h))) for i, Hb in enumerate(H_B[:7])]
PIECES[0] = (-math.inf, PIECES[0][1])
if "--exp" in sys.argv:
    PIECES.append((H86, _loglin(H86, RHO86, -1.0 / EXP_SCALE)))
else:   # log-linear between table nodes, the last segment extrapolated
    for (a, ra), (b, rb) in zip(TAB, TAB[1:]):
        PIECES.append((1000.0 * a, _loglin(1000.0 * a, ra, math.log(rb / ra) / (1000.0 * (b - a)))))
EDGES = [lo for lo, _ in PIECES] + [math.inf]


def piece_of(h):
    return bisect.bisect_right(EDGES, h) - 1


def rho_drho(h, piece=None):
    """Density and its derivative with respect to geometric altitude."""
    return PIECES[piece_of(h) if piece is None else piece][1](h)


def gravity(h):
    s = RE / (RE + h)
    return G0 * s * s, -2.0 * G0 * s * s / (RE + h)


# --- dynamics ------------------------------------------------------------------------------------
def burnout(t, y):
    return y[2] - M_R
burnout.terminal, burnout.direction = True, -1


def top(t, y):
    return y[1]
top.terminal, top.direction = True, -1


def integrate(mass_flow, y0, stop, t_max):
    """Integrate from y0 until the event stop, restarting at each atmosphere edge (h rises)."""
    t, y = 0.0, list(y0)
    while True:
        k = piece_of(y[0])
        rho_k = PIECES[k][1]

        def rhs(t, y):
            h, v, m = y
            rho, drho = rho_k(h)
            g = gravity(h)[0]
            mdot = mass_flow(h, v, m, rho, drho)
            return [v, (mdot * C - 0.5 * rho * S_CD * v * abs(v) - m * g) / m, -mdot]

        def edge(t, y):
            return y[0] - EDGES[k + 1]
        edge.terminal, edge.direction = True, 1
        sol = solve_ivp(rhs, (t, t_max), y, method="DOP853", rtol=RTOL, atol=ATOL, events=[stop, edge])
        assert sol.status == 1, "event not reached"
        if sol.t_events[0].size:
            return sol.t_events[0][0], sol.y_events[0][0]
        t, y = sol.t_events[1][0], sol.y_events[1][0]
        y[0] = EDGES[k + 1]


def fly(mass_flow, y0, t_max=2000.0):
    """Burn with mass_flow until m = m_r, then coast to apogee. Returns (apogee, v_b, t_b)."""
    t_b, yb = integrate(mass_flow, y0, burnout, t_max)
    yb[2] = M_R
    _, ya = integrate(lambda *a: 0.0, yb, top, 1e4)
    return ya[0], yb[1], t_b


def apogee_constant_q(m_o, q):
    return fly(lambda h, v, m, rho, drho: (m * gravity(h)[0] + 0.5 * rho * S_CD * q * q) / C,
               [0.0, 0.0, m_o])[0]


def apogee_constant_mdot(m_o, mdot):
    return fly(lambda *a: mdot, [0.0, 0.0, m_o], t_max=1.01 * (m_o - M_R) / mdot)[0]


def singular_mdot(h, v, m, rho, drho):
    K, dK = 0.5 * S_CD * rho, 0.5 * S_CD * drho
    g, dg = gravity(h)
    D = K * v * abs(v)
    S_h = m * dg - dK * v * v * (1 + v / C)
    S_v = -2 * K * v - 3 * K * v * v / C
    return (S_v * (D + m * g) / m - S_h * v) / (S_v * C / m - g)


def optimal(m_o):
    K0 = 0.5 * S_CD * rho_drho(0.0)[0]
    v0 = brentq(lambda v: m_o * math.exp(-v / C) * G0 - K0 * v * v * (1 + v / C), 0.0, C * math.log(m_o / M_R),
                xtol=1e-12, rtol=1e-15)
    return fly(singular_mdot, [0.0, v0, m_o * math.exp(-v0 / C)])


def best(f, lo, hi):
    r = minimize_scalar(lambda x: -f(x), bounds=(lo, hi), method="bounded",
                        options={"xatol": 1e-9 * hi, "maxiter": 500})
    return r.x, -r.fun


def case(ratio):
    m_o = M_R * ratio
    dv = C * math.log(ratio)
    q, hq = best(lambda q: apogee_constant_q(m_o, q), 1e-3 * dv, 20 * dv)
    lift = m_o * G0 / C
    f, hf = best(lambda x: apogee_constant_mdot(m_o, x), lift * 1.000001, 100 * lift)
    h_opt, v_b, t_b = optimal(m_o)
    return {"mass_ratio": ratio, "constant_q": {"q_m_s": q, "apogee_m": hq},
            "constant_mdot": {"mass_flow_kg_s": f, "apogee_m": hf},
            "optimal": {"burnout_velocity_m_s": v_b, "burn_time_s": t_b, "apogee_m": h_opt}}


def main():
    ratios = [float(x) for x in sys.argv[1:] if not x.startswith("--")] or [4.0, 6.0, 8.0]
    start = time.perf_counter()
    results = [case(r) for r in ratios]
    seconds = (time.perf_counter() - start) / len(ratios)
    print(json.dumps({"seconds_per_case": seconds, "cases": results}))


if __name__ == "__main__":
    main()
