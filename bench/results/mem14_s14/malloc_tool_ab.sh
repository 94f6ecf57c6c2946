#!/usr/bin/env bash
# mem14 (session 14): what keeping freed memory in the process would give the goal script's setup
# command, measured in the tool only (the library sets no malloc option): main's pamg-bench
# setup-profile (--solver auto --hand-over, 1 thread, 3 rounds in one process) with glibc's
# defaults against GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=2^40
# (every allocation from the heap, nothing handed back: a round reuses the last one's pages),
# alternating processes.   malloc_tool_ab.sh BUILD OUT_CSV [PAIRS]
set -euo pipefail
build=$1 out=$2 pairs=${3:-3}
matrix=${SEED_MATRIX:-/tmp/pamg_seed_1e6.petsc}
export OMP_NUM_THREADS=1
echo "pair,malloc,setup_round,setup_s,setup_cpu_s,spmv_eq,cpu_spmv_eq,page_faults,load1" > "$out"
tmp=$(mktemp)
for ((p = 1; p <= pairs; ++p)); do
  for m in default keep; do
    sleep 4
    tun=""; [[ $m == keep ]] && tun="glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=1099511627776"
    GLIBC_TUNABLES=$tun "$build/bench/pamg-bench" setup-profile --matrix "$matrix" --matrix-name mps2d-seed \
      --problems '' --threads 1 --repeats 3 --solver auto --hand-over --csv "$tmp" > /dev/null
    /usr/bin/python3 - "$p,$m" "$tmp" >> "$out" <<'PY'
import csv, sys
head, path = sys.argv[1:]
for r in csv.DictReader(l for l in open(path) if not l.startswith("#")):
    if r["phase"] == "setup":
        print(head, r["round"], r["seconds"], r["cpu_s"], r["spmv_equivalents"], r["cpu_spmv_equivalents"],
              r["page_faults"], r["load1"], sep=",")
PY
  done
done
rm -f "$tmp"
