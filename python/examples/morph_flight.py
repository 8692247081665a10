"""The default aircraft from Python: its database, the trim and modes at cruise in the unswept,
short-span shape and in the swept, long-span one, and a 40 s flight through the span morph,
open loop and under an LQR designed on the linear model, with a figure.

    python python/examples/morph_flight.py [--aircraft FILE.json] [--out DIR]

Writes ``modes.csv``, ``flight_open_loop.csv``, ``flight_lqr.csv`` and ``morph_flight.png`` (with
matplotlib) into DIR (default ``target/python_example``). The LQR weighs the eight rigid-body
states, not the altitude: it holds the airspeed and damps the phugoid the span change excites,
and lets the longer span's extra lift climb.
"""

import argparse
import math
import pathlib

import numpy as np

import morph_dynamics as md


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aircraft", help="an aircraft file (default: the built-in MAV)")
    parser.add_argument("--out", default="target/python_example")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    aircraft = md.Aircraft.from_file(args.aircraft) if args.aircraft else md.Aircraft.default()
    db = aircraft.database(progress=False)
    print(f"{aircraft.name}: {len(db.coefficients)} coefficients over {dict((k, len(v)) for k, v in db.axes.items())}")

    # Trim and modes at the two ends of the morph space.
    ends = {
        "min": {p["name"]: p["min"] for p in aircraft.parameters},
        "max": {p["name"]: p["max"] for p in aircraft.parameters},
    }
    rows = ["shape,mode,re,im,wn_radps,zeta"]
    for label, shape in ends.items():
        trim = aircraft.trim(morph=shape)
        print(f"{label}: {trim}")
        for m in aircraft.modes(trim):
            rows.append(f"{label},{m.name},{m.re:.6f},{m.im:.6f},{m.natural_frequency:.6f},{m.damping_ratio:.6f}")
            if m.im >= 0:
                print(f"  {m.name:>12}: {m.re:8.3f} {m.im:+8.3f}i /s")
    (out / "modes.csv").write_text("\n".join(rows) + "\n")

    # The last parameter from its minimum to its maximum between t = 5 s and 15 s.
    last = aircraft.parameters[-1]
    schedule = {last["name"]: (last["min"], last["max"], 5.0, 15.0)}
    start = aircraft.trim(morph={last["name"]: last["min"]})
    A, B = aircraft.linearize(start)
    K, _, poles = md.lqr(A, B, np.eye(len(md.STATES)), np.eye(len(md.INPUTS)))
    print(f"LQR: slowest closed-loop root {max(p.real for p in poles):.3f} /s")
    open_loop = aircraft.simulate(40.0, schedule, trim=start)
    closed = aircraft.simulate(40.0, schedule, controller=K, trim=start)
    for name, h in [("open_loop", open_loop), ("lqr", closed)]:
        keys = list(h)
        lines = [",".join(keys)] + [",".join(f"{h[k][i]:.6g}" for k in keys) for i in range(len(h["t_s"]))]
        (out / f"flight_{name}.csv").write_text("\n".join(lines) + "\n")
        print(f"{name}: altitude change {h['h_m'][-1] - h['h_m'][0]:+.2f} m, airspeed {h['V_mps'][-1]:.2f} m/s")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure")
        return
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for h, label, style in [(open_loop, "open loop", "-"), (closed, "LQR", "--")]:
        t = h["t_s"]
        axes[0].plot(t, h["h_m"] - h["h_m"][0], style, label=label)
        axes[1].plot(t, h["V_mps"], style, label=label)
        axes[2].plot(t, np.degrees(h["theta_rad"]), style, label=label)
    axes[0].set_ylabel("altitude change (m)")
    axes[1].set_ylabel("airspeed (m/s)")
    axes[2].set_ylabel("pitch attitude (deg)")
    axes[2].set_xlabel("t (s)")
    axes[0].set_title(f"{aircraft.name}: {last['name']} from {last['min']:g} to {last['max']:g}, 5-15 s")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(out / "morph_flight.png", dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
