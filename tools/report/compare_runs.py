#!/usr/bin/env python3
"""E of eq. 5 per figure and the stop test (2-6 s after the first figure start) of lesson run folders:
   python3 tools/report/compare_runs.py RUN [RUN ...]   (dtr-launch lesson --out RUN ...; one JSON line per run)
E from data/feedback.csv (the coach), the stop test from data/couple.csv (docs/paper-map.md)."""
import csv, sys, json
def rd(p): return list(csv.DictReader(open(p)))
for run in sys.argv[1:]:
    fb=[r for r in rd(run+'/data/feedback.csv') if r['figure']!='none' and r['session_end']=='0']
    E=[float(r['error']) for r in fb]
    figs=rd(run+'/data/figures.csv'); t0=[float(r['t_s']) for r in figs if r['kind']=='start'][0]
    c=rd(run+'/data/couple.csv'); 
    t=[float(r['t_s'])-t0 for r in c]; fx=[float(r['fi_x']) for r in c]; vx=[float(r['x_x']) for r in c]; xd=[float(r['xd_x']) for r in c]
    st=[i for i,tt in enumerate(t) if 2.0<=tt<=6.0]
    i0=st[0]; v0=max(abs(vx[j]) for j in range(max(0,i0-10),i0+1))
    peak=max(abs(fx[j]) for j in st)
    tp=next(t[j] for j in st if abs(fx[j])>=0.9*peak)-2.0
    tv=next((t[j] for j in st if abs(vx[j])<0.01),float('nan'))-2.0
    late=[abs(vx[j]) for j in st if t[j]>=5.5]
    jp=max(st,key=lambda j:abs(fx[j])); tpk=t[jp]-2.0
    # E from the couple states (eq.5, x,y,phi weights 1/3, cm/s, deg/s) over the figures
    import math
    inf=[j for j in range(len(c)) if c[j]['figure']!='none']
    e=[ (abs(float(c[j]['xd_x'])-float(c[j]['x_x']))*100+abs(float(c[j]['xd_y'])-float(c[j]['x_y']))*100+abs(float(c[j]['xd_phi'])-float(c[j]['x_phi']))*180/math.pi)/3 for j in inf]
    print(json.dumps({'run':run,'E_per_figure':[round(x,3) for x in E],'E_mean':round(sum(E)/len(E),3),
      'E_couple_mean':round(sum(e)/len(e),3),
      'stop_peak_fi_x_N':round(peak,2),'stop_t_to_90pct_force_s':round(tp,3),'stop_t_peak_s':round(tpk,3),'stop_t_to_below_1cm_s':round(tv,3),
      'stop_v_before_mps':round(v0,3),'stop_mean_abs_v_last_0.5s_mps':round(sum(late)/len(late),4)}))
