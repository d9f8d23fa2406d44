#!/usr/bin/python3
"""An activation sweep through the cosim Python module, plotted with matplotlib.

The isometric muscle block of examples/sweep/active_block.xml (the study's muscle, fibres
along z, homogeneous deformation) held at three lengths (the zmax face moved by -2, 0 and
+2 mm of 20 mm) and activated to 0, 0.25, ..., 1: the same 15 cases as
examples/sweep/activation_sweep.xml, run here in one Python process. Each case's problem is
the base file with two values set (cosim.sweep.set_xml_value, the sweep's path syntax),
solved with cosim.fem.Simulation; the force on the moving face is read after the passive
stretch (t = 0.5 s) and at full activation (t = 1 s).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/activation_sweep.py --out DIR

writes DIR/activation_sweep.csv (the columns of the CLI sweep's summary.csv) and
DIR/activation_sweep.png.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cosim  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
BASE = HERE.parent / "sweep" / "active_block.xml"


def run_case(text, stretch_mm, activation):
    text = cosim.sweep.set_xml_value(text, "boundary/prescribed[@node_set='zmax']/@scale", f"{stretch_mm:g}")
    text = cosim.sweep.set_xml_value(text, "activation/@scale", f"{activation:.12g}")
    sim = cosim.fem.Simulation(cosim.fem.parse_problem(text, source=str(BASE), base_dir=str(BASE.parent)), threads=1)
    passive = []

    def after_step(state, report):
        if abs(state.time - 0.5) < 1e-9:
            passive.append(sim.reaction("zmax")[0][2])

    result = sim.run(after_step)
    if not result.completed:
        raise RuntimeError(f"stretch {stretch_mm} mm, activation {activation}: {result.reason}")
    return passive[0], sim.reaction("zmax")[0][2], result.steps


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--activations", type=int, default=5, help="activation levels from 0 to 1")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    text = BASE.read_text()
    stretches = [-2.0, 0.0, 2.0]
    activations = np.linspace(0.0, 1.0, args.activations)
    rows = []
    for s in stretches:
        for a in activations:
            passive, total, steps = run_case(text, s, a)
            rows.append((len(rows), s, a, passive, total, steps))
            print(f"stretch {s:+g} mm, activation {a:.2f}: passive {passive:.4f} N, total {total:.4f} N")
    with open(out / "activation_sweep.csv", "w") as f:
        f.write("case,stretch_mm,activation,status,passive_Fz_N,total_Fz_N,steps\n")
        for i, s, a, p, t, n in rows:
            f.write(f"{cosim.sweep.case_name(i)},{s:g},{a:.12g},0,{p:.17g},{t:.17g},{n}\n")
    fig, ax = plt.subplots(figsize=(6, 4))
    for s in stretches:
        r = [row for row in rows if row[1] == s]
        ax.plot([row[2] for row in r], [row[4] for row in r], "o-",
                label=f"length {20 + s:g} mm (stretch {(20 + s) / 20:.2f})")
    ax.set_xlabel("activation [-]")
    ax.set_ylabel("force on the moving face [N]")
    ax.set_title("Isometric muscle block: activation sweep (cosim)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "activation_sweep.png", dpi=120)
    print(f"wrote {out / 'activation_sweep.csv'} and {out / 'activation_sweep.png'}")


if __name__ == "__main__":
    main()
