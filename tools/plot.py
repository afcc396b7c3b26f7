#!/usr/bin/python3
"""Plots of one prps run folder (history.csv): attitudes, trajectory, riser.

Usage: /usr/bin/python3 tools/plot.py RUN_DIR   (writes RUN_DIR/*.png)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_history(run_dir):
    with open(os.path.join(run_dir, "history.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    cols = {name: [float(r[i]) for r in data] for i, name in enumerate(header)}
    return cols


def plot_attitude(h, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(h["t_s"], h["pitch_pay_deg"], label="payload")
    ax.plot(h["t_s"], h["pitch_par_deg"], label="parachute")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("inertial pitch [deg]")
    ax.grid(True)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pitch_angles.png"), dpi=110)
    plt.close(fig)


def plot_trajectory(h, out):
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(h["t_s"], h["r_NO1_N_x_m"], label="payload CG")
    ax[0].plot(h["t_s"], h["r_NO3_N_x_m"], label="parachute CG")
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel("altitude [m]")
    ax[0].legend()
    ax[0].grid(True)
    ax[1].plot(h["t_s"], h["riser_tension_N"])
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("riser tension [N]")
    ax[1].grid(True)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "trajectory_riser.png"), dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    run_dir = argv[1]
    h = read_history(run_dir)
    plot_attitude(h, run_dir)
    plot_trajectory(h, run_dir)
    print(f"wrote plots to {run_dir}")


if __name__ == "__main__":
    main(sys.argv)
