"""Riser stiffness sweep, like the paper's Figs. 6-7: payload velocity and riser tension against
time for five riser stiffnesses, on the end-to-end scenario.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/riser_stiffness_sweep.py [-o PNG]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import prps  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The end-to-end case first; the others stand in while it is missing or does not validate.
CANDIDATES = ["end_to_end.toml", "srb_validation.toml", "vacuum_check.toml"]
STIFFNESSES_N_PER_M = [1e5, 3e5, 1e6, 3e6, 1e7]


def load_scenario():
    for i, name in enumerate(CANDIDATES):
        path = ROOT / "scenarios" / name
        if not path.exists():
            print(f"note: {path} not found")
            continue
        try:
            scenario = prps.Scenario.load(path)
        except prps.ScenarioError as err:
            print(f"note: {path} does not validate: {err}")
            continue
        if i > 0:
            print(f"note: using {path} instead of scenarios/{CANDIDATES[0]}")
        return scenario
    raise SystemExit("no usable scenario in scenarios/")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "-o", "--output", default=str(ROOT / "results" / "riser_stiffness_sweep.png")
    )
    args = parser.parse_args()

    scenario = load_scenario()
    fig, (ax_v, ax_t) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for stiffness in STIFFNESSES_N_PER_M:
        scenario["riser.stiffness_N_per_m"] = stiffness
        r = prps.simulate(scenario)
        label = f"K = {stiffness:.0e} N/m"
        if not r.ok:
            print(f"note: {label}: {r.status} at t = {r.t_final_s:.3f} s ({r.message})")
            label += f" ({r.status})"
        speed = np.sqrt(r["vx0_m_per_s"] ** 2 + r["vy0_m_per_s"] ** 2 + r["vz0_m_per_s"] ** 2)
        ax_v.plot(r.time, speed, label=label)
        ax_t.plot(r.time, r["riser_tension_N"] / 1e3, label=label)
        print(f"{label}: max riser tension {r['riser_tension_N'].max() / 1e3:.1f} kN, "
              f"final payload speed {speed[-1]:.2f} m/s")

    ax_v.set_ylabel("payload velocity [m/s]")
    ax_t.set_ylabel("riser tension [kN]")
    ax_t.set_xlabel("t [s]")
    ax_v.set_title(f"{scenario.name}: riser stiffness sweep (cf. paper Figs. 6-7)")
    for ax in (ax_v, ax_t):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    out = pathlib.Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
