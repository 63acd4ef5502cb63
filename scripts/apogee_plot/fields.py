"""The fields of apogee's outputs that the pictures read, each output's as `apogee fields OUTPUT`
names them (CSV column or JSON path). tests/cli/test_plots.sh checks every name here against
that command, so a field renamed in the tool fails the test instead of leaving a picture empty.

Besides these, each row has its frame, which `apogee fields` does not list: `case`, the swept
leaves and `strategy` (CSV; JSON: `case`, `parameters`, the strategy as a key or a field), a
flight's `series` and a summary's `summary` (JSON), a dispersion row's `quantity` (CSV) and a
sample's `sample` and `values` (the varied leaves; CSV: the leaves' paths as columns)."""

SERIES = ("t_s", "mass_kg", "thrust_N", "v_m_s", "h_m", "a_m_s2", "mach", "dynamic_pressure_Pa",
          "phase")
# The extra series columns of a flight from an inclined rail or in wind (docs/theory/plane.md,
# section 7), which `apogee fields simulate` does not list: a series' extras are named by the
# flight that has them.
PLANE_SERIES = ("x_m", "angle_of_attack_deg")
SUMMARY = ("solution", "burnout_altitude_m", "coast_altitude_m", "apogee_m")
CURVE = ("phi_percent", "apogee_m", "approximate_apogee_m")
STATISTICS = ("count", "mean", "sd", "p1", "p5", "p10", "p50", "p90", "p95", "p99")

READ = {
    "optimize": ("status", "error", "apogee_m", "motor", "time_scale", "best_time_scale"),
    "simulate": SERIES,
    "simulate-summary": SUMMARY,
    "curve": CURVE,
    "dispersion": ("strategy", "status", "error", "nominal_apogee_m", "failed") + STATISTICS,
    "dispersion-samples": ("apogee_m",),
    "size": ("strategy", "status", "error", "solve_for", "target_apogee_m", "value", "apogee_m"),
}
