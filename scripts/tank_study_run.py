#!/usr/bin/python3
"""The tank's size study (docs/history/tank-log.md, "The 2×10⁵ study"): the moving run at each
size for the same small number of steps, with the CPU and wall time of every step.

usage: tank_study_run.py OUT_DIR [--sizes 8500,30000,80000,200000] [--steps 6] [--threads 2]
                         [--bin build/mps_app/pamg-mps]

Each size runs `nice /usr/bin/time -v pamg-mps tank --particles N --revolutions R --no-plot` in
OUT_DIR/pN, one after another, threads bound (OMP_PROC_BIND=true OMP_PLACES=cores), R chosen so
that the run stops after exactly --steps steps (the run takes whole steps, ceil(R * steps per
revolution)). summary.json has only the wall time of the steps, so this script samples the
process's utime + stime (/proc/PID/stat) and its torque.csv (one line a step) every 0.2 s and
writes OUT_DIR/pN/steps.csv: step, wall and CPU seconds since launch when the step's line
appeared, the load average then, and after_exit = 1 for a last step the
sampler missed (its CPU is the process's total from /usr/bin/time, its wall the exit's). The first step's row also carries the start-up (fill,
geometry); scripts/tank_study_table.py takes the per-step numbers from steps 2 on.
/usr/bin/time -v's report (peak memory) is in OUT_DIR/pN/time.txt.
"""
import argparse
import math
import os
import subprocess
import time


def steps_per_revolution(particles, courant=0.5, diameter=1.0 / 3.0):
    # As tank/run.cpp: l0 = cbrt(liquid volume / particles), dt = courant l0 / (pi N D), N = 1/s.
    l0 = (math.pi / 4.0 / particles) ** (1.0 / 3.0)
    return math.ceil(math.pi * diameter / (courant * l0))


def cpu_seconds(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime, stime


def lines(path):
    try:
        with open(path) as f:
            return sum(1 for _ in f) - 1
    except OSError:
        return 0


def run(a, n):
    out = os.path.join(a.out, f"p{n}")
    os.makedirs(out, exist_ok=True)
    spr = steps_per_revolution(n)
    rev = (a.steps - 0.5) / spr  # ceil(rev * spr) = steps even if spr is off by a few
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads), OMP_PROC_BIND="true", OMP_PLACES="cores")
    cmd = ["nice", "-n", "10", "/usr/bin/time", "-v", "-o", os.path.join(out, "time.txt"), a.bin, "tank",
           "--particles", str(n), "--revolutions", f"{rev:.9g}", "--out", out, "--threads", str(a.threads),
           "--no-plot"]
    print(" ".join(cmd), flush=True)
    torque = os.path.join(out, "torque.csv")
    if os.path.exists(torque):
        os.remove(torque)
    t0 = time.monotonic()
    with open(os.path.join(out, "stderr.txt"), "w") as err:
        proc = subprocess.Popen(cmd, stderr=err, env=env)
        child, rows, done = None, [], 0
        while proc.poll() is None:
            if child is None:  # nice execs time, which forks pamg-mps
                r = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True)
                child = int(r.stdout.split()[0]) if r.stdout.strip() else None
            k = lines(torque)
            if k > done and child is not None:
                c = cpu_seconds(child)
                if c is not None:
                    for s in range(done + 1, k + 1):
                        rows.append((s, time.monotonic() - t0, c, os.getloadavg()[0], 0))
                        print(f"  p{n} step {s}: wall {rows[-1][1]:.1f} s, cpu {c:.1f} s, load {rows[-1][3]:.1f}",
                              flush=True)
                    done = k
            time.sleep(0.2)
    # Steps whose line appeared after the last sample: the process has gone, so their CPU is
    # /usr/bin/time's total (it includes writing liquid_final.csv) and they are marked.
    t = dict(l.strip().rsplit(": ", 1) for l in open(os.path.join(out, "time.txt")) if ": " in l)
    total = float(t["User time (seconds)"]) + float(t["System time (seconds)"])
    for s in range(done + 1, lines(torque) + 1):
        rows.append((s, time.monotonic() - t0, total, os.getloadavg()[0], 1))
    with open(os.path.join(out, "steps.csv"), "w") as f:  # a failed run keeps its steps too
        f.write("step,wall_seconds,cpu_seconds,load,after_exit\n")
        for s, w, c, ld, late in rows:
            f.write(f"{s},{w:.3f},{c:.3f},{ld:.2f},{late}\n")
    if proc.returncode != 0:
        print(f"{' '.join(cmd)} failed ({proc.returncode}); see {out}/stderr.txt", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--sizes", default="8500,30000,80000,200000")
    ap.add_argument("--steps", type=int, default=6)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--bin", default="build/mps_app/pamg-mps")
    a = ap.parse_args()
    for n in (int(s) for s in a.sizes.split(",")):
        run(a, n)


if __name__ == "__main__":
    main()
