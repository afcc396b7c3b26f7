"""What calling prps from Python costs: a 1000-step run through prps.simulate against the same
model build and simulation looped in C++ (prps._simulate_cpp_only_seconds), so the difference is
the binding alone (scenario copy, GIL release, Result with its unit-converted buffer).

    PYTHONPATH=build/python /usr/bin/python3 python/bench_python_overhead.py

Prints the figure; not a test, because timings on a shared machine would make it flaky. The
issue's target is within 5 %.
"""

import argparse
import pathlib
import time

import prps

ROOT = pathlib.Path(__file__).resolve().parents[1]


def thousand_step_scenario(path):
    # RK4 at 1 ms for 1 s: exactly 1000 steps, 101 output rows, with the scenario's physics.
    sc = prps.Scenario.load(path)
    sc.update({"integrator.method": "rk4", "integrator.step_s": 1e-3, "run.end_time_s": 1.0,
               "run.output_interval_s": 0.01})
    return sc


def python_seconds(sc, repeats):
    start = time.perf_counter()
    for _ in range(repeats):
        prps.simulate(sc)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "srb_validation.toml"))
    parser.add_argument("--repeats", type=int, default=20, help="runs per timed block")
    parser.add_argument("--rounds", type=int, default=7, help="timed blocks per side (min taken)")
    args = parser.parse_args()

    sc = thousand_step_scenario(args.scenario)
    steps = prps.simulate(sc).summary["statistics"]["steps"]
    # Warm-up both paths, then interleave the blocks so drifts in machine load hit both alike.
    prps._simulate_cpp_only_seconds(sc, args.repeats)
    python_seconds(sc, args.repeats)
    cpp, py = [], []
    for _ in range(args.rounds):
        cpp.append(prps._simulate_cpp_only_seconds(sc, args.repeats) / args.repeats)
        py.append(python_seconds(sc, args.repeats) / args.repeats)
    ratio = min(py) / min(cpp)
    print(f"scenario {sc.name}, {steps} RK4 steps per run, best of {args.rounds} x {args.repeats}")
    print(f"  C++ only          {min(cpp) * 1e3:8.3f} ms per run")
    print(f"  Python simulate() {min(py) * 1e3:8.3f} ms per run")
    print(f"  ratio {ratio:.4f} (overhead {100 * (ratio - 1):+.2f} %; target within 5 %: "
          f"{'yes' if ratio <= 1.05 else 'no'})")


if __name__ == "__main__":
    main()
