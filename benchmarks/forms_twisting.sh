#!/usr/bin/env bash
# The forms of paper §4 on the twisting column (§11.4, M1, to 0.1 s,
# doc/forms.md): total Lagrangian, velocity shifting (Fickian law, A = 0.01
# and 0.1), updated reference (F_bar_Psi = I), the ALE system with the
# prescribed motion of prm/twisting_column_ale.prm, and total Lagrangian
# FV. Monitors in /tmp/alesph-forms-twist/NAME/; a summary line each
# (probe A at the top, its twist, energy, balance) on stdout.
#
#   benchmarks/forms_twisting.sh [BUILD/alesph]     (default build/alesph)
set -u
cd "$(dirname "$0")/.."
B=$(readlink -f "${1:-build/alesph}"); O=/tmp/alesph-forms-twist; mkdir -p $O
run() { n=$1; shift; nice $B "$@" --set "G - Output/Directory=$O/$n" --set "G - Output/Write VTU=false" > $O/$n.log 2>&1; echo "$n exit $?"; }
run tl prm/twisting_column.prm
run vs001 prm/twisting_column.prm --set "C - Discretisation/Formulation=velocity_shifting"
run vs01 prm/twisting_column.prm --set "C - Discretisation/Formulation=velocity_shifting" --set "C - Discretisation/Shifting coefficient=0.1"
run ur prm/twisting_column.prm --set "C - Discretisation/Formulation=updated_reference"
# the reference update (ours, doc/forms.md)
run ur_i10 prm/twisting_column.prm --set "C - Discretisation/Formulation=updated_reference" --set "C - Discretisation/Reference update interval=10"
run ur_s02 prm/twisting_column.prm --set "C - Discretisation/Formulation=updated_reference" --set "C - Discretisation/Reference update stretch=0.2"
run ale prm/twisting_column_ale.prm
run fv prm/twisting_column.prm --set "C - Discretisation/Method=fv"
/usr/bin/python3 - <<'PY'
import csv
O = "/tmp/alesph-forms-twist"
for n in ["tl", "vs001", "vs01", "ur", "ur_i10", "ur_s02", "ale", "fv"]:
    r = list(csv.DictReader(open(f"{O}/{n}/monitors.csv"), skipinitialspace=True))
    e, E0 = r[-1], float(r[0]["total_energy"])
    print(f"{n}: steps {e['step']}, t {float(e['time']):.4g}, probe A u = "
          f"({float(e['probe_A_ux']):.5f}, {float(e['probe_A_uy']):.5f}, "
          f"{float(e['probe_A_uz']):.5f}) m, twist {float(e['probe_A_twist']):.4f} rad, "
          f"E/E0 {float(e['total_energy']) / E0:.5f}, balance/E0 "
          f"{float(e['energy_balance']) / E0:.2e}")
PY
