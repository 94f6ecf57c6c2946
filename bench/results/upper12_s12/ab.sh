#!/bin/bash
# alternating A/B: base vs branch, 5 processes each, per solver
cd /tmp/upper12/ab
for s in auto bicgstab; do for p in 1 2 3 4 5; do for v in base new; do
  bin=/tmp/upper12/base-bench; [ $v = new ] && bin=/tmp/upper12/new-bench
  OMP_NUM_THREADS=1 nice $bin setup-profile --matrix /tmp/pamg_seed_1e6.petsc --problems '' --threads 1 --repeats 3 --hand-over --no-solve --solver $s --csv $v-$s-$p.csv > $v-$s-$p.out 2>&1
done; done; done
