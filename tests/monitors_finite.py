#!/usr/bin/env python3
"""Every prm file (and the method / formulation variants the benchmarks
use) writes finite monitors: no nan or inf in any column of monitors.csv
after a few steps, and external_work and energy_balance present wherever
the run does not say at its start that its balance cannot close.

    monitors_finite.py ALESPH PRM_DIR WORK_DIR
"""
import csv, math, os, subprocess, sys

alesph, prm_dir, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
tl = ["C - Discretisation/Formulation=total_lagrangian", "I - ALE motion/Motion=none"]
cases = [(p[:-4], p, []) for p in sorted(os.listdir(prm_dir)) if p.endswith(".prm")]
cases += [
    ("coining_tl", "coining.prm", tl),
    ("coining_fv", "coining.prm", ["C - Discretisation/Method=fv"]),
    ("stretching_bar_tl", "stretching_bar.prm", tl),
    ("taylor_bar_ale_fv", "taylor_bar_ale.prm", ["C - Discretisation/Method=fv"]),
    ("taylor_bar_ale_logarithmic", "taylor_bar_ale.prm",
     ["I - ALE motion/Plastic remap=logarithmic",
      "I - ALE motion/Plastic remap split=stages",
      "I - ALE motion/Plastic remap energy=free"]),
    ("box_ale_piston", "box.prm",
     ["C - Discretisation/Formulation=ale", "I - ALE motion/Motion=sinusoidal",
      "E - Box/Initial velocity=0;0;0", "E - Box/Face y+/Condition=velocity",
      "E - Box/Face y+/Velocity=0; -5*min(t/0.002,1); 0"]),
    ("box_classical", "box.prm",
     ["C - Discretisation/Formulation=classical_total_lagrangian"]),
]
failed = 0
for name, prm, sets in cases:
    out = os.path.join(work, name)
    args = [alesph, os.path.join(prm_dir, prm), "--set", "G - Output/Directory=" + out,
            "--set", "G - Output/Write VTU=false", "--set", "D - Time/Maximum steps=5",
            "--set", "A - Scene/Resolution=M1"]
    for s in sets:
        args += ["--set", s]
    run = subprocess.run(args, capture_output=True, text=True)
    rows = list(csv.reader(open(os.path.join(out, "monitors.csv")))) if run.returncode == 0 else []
    head = [h.strip() for h in rows[0]] if rows else []
    bad = [head[j] for r in rows[1:] for j, x in enumerate(r)
           if not math.isfinite(float(x))]
    says = "no energy balance in this run" in run.stdout
    has = "external_work" in head and "energy_balance" in head
    ok = run.returncode == 0 and len(rows) >= 6 and not bad and (has != says)
    failed += not ok
    print("%-28s exit %d, %d rows, non-finite: %s, balance %s: %s" % (
        name, run.returncode, max(len(rows) - 1, 0),
        ",".join(sorted(set(bad))) or "none",
        "tracked" if has else "not tracked (said at start)" if says else "MISSING",
        "ok" if ok else "FAILED"))
sys.exit(1 if failed else 0)
