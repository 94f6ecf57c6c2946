import csv,glob,statistics as st,collections
def load(f):
    rows=[r for r in csv.DictReader(l for l in open(f) if not l.startswith('#'))]
    by=collections.defaultdict(list)
    for r in rows: by[r['round']].append(r)
    best=None
    for rd,rs in by.items():
        tot=sum(float(r['cpu_s']) for r in rs if r['phase']=='setup')
        up=sum(float(r['cpu_s']) for r in rs if r['phase']=='cycle_upper')
        up0=sum(float(r['cpu_s']) for r in rs if r['phase']=='cycle_upper' and r['level']=='0')
        fin=sum(float(r['cpu_s']) for r in rs if r['phase']=='finish')
        sp=float(rs[0]['spmv_cpu_s'])
        d=dict(total=tot,upper=up,upper0=up0,finish=fin,spmv=sp,load=float(rs[0]['load1']))
        if best is None or tot<best['total']: best=d
    return best
for s in ['auto','bicgstab']:
    for v in ['base','new']:
        ds=[load(f) for f in sorted(glob.glob(f'bench/results/upper12_s12/{v}-{s}-*.csv')) if 'wrote' in open(f[:-4]+'.out').read()]
        if not ds: continue
        m=lambda k: st.median(d[k] for d in ds)
        eq=lambda k: st.median(d[k]/d['spmv'] for d in ds)
        print(f"{s:9s} {v:4s} n={len(ds)} setupCPU {m('total'):.4f}s ({eq('total'):.1f} eq)  cycle_upper {m('upper'):.4f}s ({eq('upper'):.2f} eq) L0 {m('upper0'):.4f}s  finish {m('finish'):.4f}s  spmvCPU {m('spmv'):.4f} load {m('load'):.1f}")
print("per process (cycle_upper CPU s, all levels / level 0):")
for s in ['auto','bicgstab']:
    for v in ['base','new']:
        ds=[load(f) for f in sorted(glob.glob(f'bench/results/upper12_s12/{v}-{s}-*.csv')) if 'wrote' in open(f[:-4]+'.out').read()]
        print(s,v,' '.join(f"{d['upper']:.4f}/{d['upper0']:.4f}" for d in ds), ' total', ' '.join(f"{d['total']:.3f}" for d in ds))
