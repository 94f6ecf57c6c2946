#!/usr/bin/python3
# mem14: page zeroing and zero fills in `perf script -F comm,ip,sym` (or time,ip,sym) output of a
# `perf record --call-graph dwarf` run, by the first pamg frame above them.
#   perf_zeroing.py whole SCRIPT_TXT        the whole process: share of all samples in clear_page_erms
#   perf_zeroing.py setups SCRIPT_TXT HZ    per Solver construction (a run of samples under
#                                           pamg::Solver::Solver: setup-profile's rounds): kernel
#                                           share, clear_page_erms and memset by caller, in ms
import collections, re, sys


def samples(path):
    cur = []
    for line in open(path, errors="replace"):
        if line.strip():
            cur.append(line.rstrip("\n"))
        elif cur:
            yield cur[1:]
            cur = []
    if cur:
        yield cur[1:]


def caller(frames):
    """The first pamg function among frames (argument lists and anonymous namespaces cut)."""
    for f in frames:
        parts = f.split(None, 1)
        if len(parts) < 2:
            continue
        sym = parts[1].replace("(anonymous namespace)::", "")
        if "pamg::" in sym:
            return re.sub(r"\(.*", "", sym.split(" (")[0])[:70]
    return "?"


def is_clear(frames):
    return bool(frames) and "clear_page" in frames[0]


def whole(path):
    total, zero = 0, collections.Counter()
    for frames in samples(path):
        total += 1
        if is_clear(frames):
            zero[caller(frames)] += 1
    print(f"samples {total}, in clear_page_erms {sum(zero.values())} "
          f"({100 * sum(zero.values()) / total:.1f} %)")
    for who, n in zero.most_common(20):
        print(f"{100 * n / total:6.2f} %  {who}")


def setups(path, hz):
    rounds, inside = [], False
    for frames in samples(path):
        in_setup = any("Solver::Solver" in f for f in frames)
        if in_setup and not inside:
            rounds.append({"n": 0, "kernel": 0, "clear": collections.Counter(),
                           "memset": collections.Counter()})
        inside = in_setup
        if not in_setup:
            continue
        r = rounds[-1]
        r["n"] += 1
        if frames and frames[0].split()[0].startswith("ffffffff"):
            r["kernel"] += 1
        if is_clear(frames):
            r["clear"][caller(frames)] += 1
        k = next((i for i, f in enumerate(frames) if "memset" in f), None)
        if k is not None:
            r["memset"][caller(frames[k + 1:])] += 1
    ms = lambda n: 1e3 * n / hz
    for i, r in enumerate(x for x in rounds if x["n"] >= 50):
        n = r["n"]
        print(f"setup {i}: {ms(n):.0f} ms sampled, kernel {100 * r['kernel'] / n:.1f} %, "
              f"clear_page {100 * sum(r['clear'].values()) / n:.1f} %, "
              f"memset (with its faults) {100 * sum(r['memset'].values()) / n:.1f} %")
        print("  clear_page_erms by caller (ms): " +
              ", ".join(f"{w} {ms(c):.1f}" for w, c in r["clear"].most_common(8)))
        print("  memset by caller (ms): " +
              ", ".join(f"{w} {ms(c):.1f}" for w, c in r["memset"].most_common(6)))


if __name__ == "__main__":
    if sys.argv[1] == "whole":
        whole(sys.argv[2])
    else:
        setups(sys.argv[2], float(sys.argv[3]))
