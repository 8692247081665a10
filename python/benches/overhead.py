"""What a call through the Python package costs beyond the same Rust call, measured side by side
in one run: `cargo bench -p morph-dynamics-cli --bench python_overhead` prints the Rust medians, this
script the Python ones of the same calls (AVL's 737 sample at α = 3°, 1505 vortices; a 200 s
flight of the default aircraft through its span morph at 100 Hz), and the ratios.

    python python/benches/overhead.py [--rust-times FILE]   (FILE: the bench's output)
"""

import argparse
import pathlib
import statistics
import subprocess
import time

import morph_dynamics as md

ROOT = pathlib.Path(__file__).resolve().parents[2]


def median(f, runs):
    f()
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rust-times", help="the Rust bench's output (default: run it)")
    args = parser.parse_args()
    if args.rust_times:
        text = open(args.rust_times).read()
    else:
        cmd = ["cargo", "bench", "-q", "-p", "morph-dynamics-cli", "--bench", "python_overhead"]
        text = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True).stdout
    rust = {line.split()[0]: float(line.split()[1]) for line in text.splitlines() if line.strip()}

    b737 = str(ROOT / "crates/panel/tests/data/avl_samples/b737.avl")
    python = {"avl_case": median(lambda: md.avl_case(b737, alpha=3.0), 21)}
    mav = md.Aircraft.default()
    mav.database(progress=False)
    trim = mav.trim()
    schedule = {"span": (0.0, 1.0, 5.0, 15.0)}
    python["simulate_200s"] = median(lambda: mav.simulate(200.0, schedule, trim=trim), 11)
    for name, seconds in python.items():
        print(f"{name}: Python {seconds * 1e3:.2f} ms, Rust {rust[name] * 1e3:.2f} ms, ratio {seconds / rust[name]:.3f}")


if __name__ == "__main__":
    main()
