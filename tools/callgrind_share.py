#!/usr/bin/env python3
"""Share of instructions by room, from a callgrind profile of a whole plan:

    valgrind --tool=callgrind --callgrind-out-file=cg.out build-prof/tools/carrt plan ...
    callgrind_annotate --inclusive=no --auto=no --threshold=100 cg.out | python3 tools/callgrind_share.py

Code inlined from kernels/ or spatial/ headers (and nanoflann, xsimd, intrinsics,
Eigen) counts for those rooms, wherever it was inlined; libm is listed apart.
"""
import sys, re
tot = 0; cats = {}
for line in sys.stdin:
    m = re.match(r'\s*([\d,]+) \(\s*[\d.]+%\)\s+(.*?):(.*)$', line)
    if not m or 'PROGRAM TOTALS' in line: continue
    ir = int(m.group(1).replace(',', '')); f = m.group(2); fn = m.group(3)
    tot += ir
    head = fn.split('(')[0]
    if re.search(r'/(kernels|spatial)/|nanoflann|xsimd|intrin\.h|eigen3', f) or re.search(r'carrt::(kernels|spatial)::|nanoflann::', head):
        c = 'kernels+spatial'
    elif 'strtod' in fn or 'read_grid' in fn or 'load_scenario' in fn or 'nlohmann' in fn: c = 'scenario loading'
    elif 'libm' in fn or 'hypot' in fn: c = 'libm (hypot, called from engine and kernels)'
    elif 'tbb' in fn or 'tbb' in f: c = 'oneTBB scheduling'
    elif '/engine/' in f or 'carrt::' in head: c = 'engine (planner bookkeeping)'
    else: c = 'other (libstdc++, libc)'
    cats[c] = cats.get(c, 0) + ir
for k, v in sorted(cats.items(), key=lambda x: -x[1]): print(f'{v / tot * 100:6.2f}%  {k}')
print('total Ir', tot)
