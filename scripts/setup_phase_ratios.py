#!/usr/bin/python3
"""Per-phase 2-thread/1-thread table of two `pamg-bench setup-profile` CSVs (one at 1 thread,
one at 2), each at its fastest round by setup_s, as bench/issue12_goals.sh's summary takes it.
Phases are summed over passes; levels are grouped as 0, 1 and 2+ (-1: before the hierarchy).
Columns: wall s at 1 and 2 threads, their ratio (the speed-up), process CPU s at both, the
phase's share of the 2-thread setup, and what the 2-thread setup loses to it against a perfect
2x (t2 - t1 / 2).

    /usr/bin/python3 scripts/setup_phase_ratios.py T1.csv T2.csv [--markdown]
"""
import collections
import csv
import sys


def fastest_round(path):
    rows = [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#"))]
    if not rows:
        sys.exit(f"setup_phase_ratios: no rows in {path}")
    setup = {r["round"]: float(r["setup_s"]) for r in rows}
    best = min(setup, key=setup.get)
    phases = collections.defaultdict(lambda: [0.0, 0.0])
    for r in rows:
        if r["round"] != best or r["phase"] == "setup":  # the whole setup: its own row below
            continue
        level = int(r["level"])
        group = "-" if level < 0 else str(level) if level < 2 else "2+"
        phases[(r["phase"], group)][0] += float(r["seconds"])
        phases[(r["phase"], group)][1] += float(r["cpu_s"])
    return setup[best], phases


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    md = "--markdown" in argv
    (s1, p1), (s2, p2) = fastest_round(argv[0]), fastest_round(argv[1])
    keys = sorted(set(p1) | set(p2), key=lambda k: -p1.get(k, [0, 0])[0])
    head = ["phase", "level", "t1 s", "t2 s", "t1/t2", "t1 CPU s", "t2 CPU s", "share of t2",
            "lost vs 2x s"]
    out = [head]
    for k in keys:
        w1, c1 = p1.get(k, [0.0, 0.0])
        w2, c2 = p2.get(k, [0.0, 0.0])
        if max(w1, w2) < 5e-4:
            continue  # below the timer's use
        out.append([k[0], k[1], f"{w1:.4f}", f"{w2:.4f}", f"{w1 / w2:.2f}" if w2 > 0 else "-",
                    f"{c1:.4f}", f"{c2:.4f}", f"{w2 / s2:.1%}", f"{w2 - w1 / 2:+.4f}"])
    out.append(["setup", "all", f"{s1:.4f}", f"{s2:.4f}", f"{s1 / s2:.2f}", "", "", "100%",
                f"{s2 - s1 / 2:+.4f}"])
    if md:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in out[1:]:
            print("| " + " | ".join(r) + " |")
    else:
        widths = [max(len(r[i]) for r in out) for i in range(len(head))]
        for r in out:
            print("  ".join(c.rjust(w) if i > 1 else c.ljust(w) for i, (c, w) in
                            enumerate(zip(r, widths))))


if __name__ == "__main__":
    main(sys.argv[1:])
