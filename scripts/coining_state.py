"""The end state of a coining run (doc/ale_plasticity.md, "How strong a
material motion coining's edge takes"): reads DIR/monitors.csv and the
last VTU of DIR and prints one CSV row body:
reached_us, steps, probe_ux_mm, probe_uy_mm, J_Psi_min, J_Psi_max,
eps_p_max, J_max, min_neighbour_ratio.
    scripts/coining_state.py DIR"""
import csv, glob, sys, os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_vtu import read_vtu

d = sys.argv[1]
rows = list(csv.DictReader(open(d + '/monitors.csv'), skipinitialspace=True))
last = rows[-1]
vtu = sorted(glob.glob(d + '/solution_*.000.vtu'))[-1]
v = read_vtu(vtu)
jp = v['J_Psi'] if 'J_Psi' in v else v['J'] * 0 + 1
print('%.1f, %d, %.4f, %.4f, %.3f, %.3f, %.2f, %.2f, %.3g' % (
    float(last['time']) * 1e6, int(last['step']),
    float(last['probe_coin_ux']) * 1e3, float(last['probe_coin_uy']) * 1e3,
    jp.min(), jp.max(), v['plastic_strain'].max(), v['J'].max(),
    float(last['min_neighbour_distance_ratio'])))
