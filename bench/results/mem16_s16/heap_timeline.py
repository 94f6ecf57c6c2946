# heaptrack's raw file -> the large allocations in time order: size, when made and freed, stack.
import sys, subprocess, re
strings=[None]; ips=[None]; traces=[None]; allocs=[]
t=0; events=[]
for line in open(sys.argv[1]):
    p=line.rstrip('\n').split(' ')
    k=p[0]
    if k=='s': strings.append(line[2:].rstrip('\n').split(' ',1)[1] if False else ' '.join(p[2:]))
    elif k=='i':
        fn = int(p[3],16) if len(p)>3 else 0
        ips.append(fn)
    elif k=='t': traces.append((int(p[1],16), int(p[2],16)))
    elif k=='a': allocs.append((int(p[1],16), int(p[2],16)))
    elif k=='c': t=int(p[1],16)
    elif k=='+': events.append(('+',int(p[1],16),t))
    elif k=='-': events.append(('-',int(p[1],16),t))
def stack(ti, depth=8):
    out=[]
    while ti and len(out)<depth:
        ip, parent = traces[ti]
        f = ips[ip]
        name = strings[f] if f else '?'
        name = re.sub(r'\(.*','',name)
        if 'pamg' in name or 'main' == name or 'std::vector' in name: out.append(name.replace('pamg::',''))
        ti = parent
    return ' < '.join(out[:5])
live={}; cur=0; peak=0
thr=float(sys.argv[2]) if len(sys.argv)>2 else 1e6
rows=[]
for e,ai,tt in events:
    size,ti=allocs[ai]
    if e=='+':
        cur+=size; live.setdefault(ai,[]).append((tt,len(rows)))
        if size>=thr: rows.append([tt,None,size,stack(ti),cur])
        else: rows.append(None)
    else:
        cur-=size
        if ai in live and live[ai]:
            t0,ri=live[ai].pop()
            if rows[ri] is not None: rows[ri][1]=tt
    peak=max(peak,cur)
print("alloc_ms,free_ms,MB,heap_after_MB,where")
for r in rows:
    if r: print("%d,%s,%.2f,%.1f,%s"%(r[0], r[1] if r[1] is not None else 'kept', r[2]/1e6, r[4]/1e6, r[3]))
print("# peak heap %.1f MB"%(peak/1e6))
