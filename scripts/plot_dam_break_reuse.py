#!/usr/bin/python3
"""The dam break's PPE setup share, full setup every step against the aggregates kept between
steps (issue 12 item 4: goal, the share halved), from pamg-bench dam-break-scaling --reuse off,on.

  plot_dam_break_reuse.py reuse.csv out.png

Left: the setup's share of the PPE in process CPU time (setup_share_cpu) per fluid particle
count, full and reuse, with the goal (half the full share) marked. Right: wall microseconds per
particle and step. Every number is the CSV's; the load of the run is in the title.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path, out):
    with open(path) as f:
        lines = f.readlines()
    load = next((l.split(":", 1)[1].strip() for l in lines if l.startswith("# load_average")), "?")
    rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    rows = [r for r in rows if r["solver"] == "pa-amg"]
    sizes = sorted({int(r["fluid_particles"]) for r in rows})
    get = {(int(r["fluid_particles"]), r["reuse"]): r for r in rows}
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    x = range(len(sizes))
    w = 0.38
    full = [100 * float(get[(n, "0")]["setup_share_cpu"]) for n in sizes]
    reuse = [100 * float(get[(n, "1")]["setup_share_cpu"]) for n in sizes]
    ax1.bar([i - w / 2 for i in x], full, w, label="full setup every step", color="C0")
    ax1.bar([i + w / 2 for i in x], reuse, w, label="reuse (remap)", color="C4")
    for i, f in enumerate(full):
        ax1.plot([i + 0.02, i + w + 0.02], [f / 2, f / 2], "k--", lw=1,
                 label="goal: half the full share" if i == 0 else None)
    ax1.set_xticks(list(x), [f"{n:,}" for n in sizes])
    ax1.set_xlabel("fluid particles")
    ax1.set_ylabel("setup / PPE, CPU time [%]")
    ax1.legend(fontsize=8)
    usf = [float(get[(n, "0")]["step_us_per_particle"]) for n in sizes]
    usr = [float(get[(n, "1")]["step_us_per_particle"]) for n in sizes]
    ax2.bar([i - w / 2 for i in x], usf, w, label="full setup every step", color="C0")
    ax2.bar([i + w / 2 for i in x], usr, w, label="reuse (remap)", color="C4")
    ax2.set_xticks(list(x), [f"{n:,}" for n in sizes])
    ax2.set_xlabel("fluid particles")
    ax2.set_ylabel("step time per particle, wall [µs]")
    ax2.legend(fontsize=8)
    fig.suptitle(f"Dam break PPE, 1 thread, 20 steps from one state (load {load})", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
