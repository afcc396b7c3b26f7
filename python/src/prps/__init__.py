"""prps: the 12-DoF Parachute-Riser-Payload System simulator from Python.

    import prps
    sc = prps.Scenario.load("scenarios/srb_validation.toml")
    sc["riser.stiffness_N_per_m"] = 2e6          # validated like the CLI; prps.ScenarioError if not
    r = prps.simulate(sc)                        # the GIL is released while it runs
    r.time, r["riser_tension_N"], r.summary      # NumPy views in the CSV's units, summary.json
    prps.eom(sc, q, u, t=0.0)                    # what `prps eom` prints, with NumPy arrays

Everything is implemented in C++ (prps._core); this file only re-exports it.
"""

from ._core import (  # noqa: F401
    DynamicsError,
    Q_NAMES,
    Result,
    Scenario,
    ScenarioError,
    U_NAMES,
    __version__,
    _simulate_cpp_only_seconds,
    eom,
    simulate,
)

# Monte Carlo campaigns (a later issue) join here: prps.monte_carlo(campaign, threads=...)
# returning the per-run table as a dict of arrays, or a pandas DataFrame when pandas is present.

__all__ = [
    "DynamicsError",
    "Q_NAMES",
    "Result",
    "Scenario",
    "ScenarioError",
    "U_NAMES",
    "eom",
    "simulate",
]
