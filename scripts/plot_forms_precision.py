"""Precision against work (the number of the cube's particles, no wall
times) of the forms of §4 on the manufactured solution, from the output of
benchmarks/forms_verification.sh (doc/forms.md).

    /usr/bin/python3 scripts/plot_forms_precision.py \
        doc/results/forms_verification.txt doc/results/forms_precision.png

One row per amplitude (U0 = 5e-4 m, the paper's, to 1e-3 s; U0 = 0.02 m,
ours, to 5e-3 s), one column per field (v, P, theta): the relative L2
error at the end against N^3, the cube's particles (the dummy band not
counted), per form, with a slope-2 guide.
"""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

text, out = open(sys.argv[1]).read(), sys.argv[2]
pattern = re.compile(r"^(\w+)( U0=0\.02)? (\d+) steps \d+ errors v (\S+) P (\S+) "
                     r"theta (\S+)", re.M)
data = {}
for m in pattern.finditer(text):
    form, big, n = m.group(1), bool(m.group(2)), int(m.group(3))
    data.setdefault((big, form), []).append(
        (n ** 3, [float(m.group(k)) for k in (4, 5, 6)]))
header = text.splitlines()[0].lstrip("# ")
style = {"total_lagrangian": ("k", "o", "-"),
         "updated_reference": ("tab:blue", "s", "--"),
         "velocity_shifting": ("tab:orange", "^", ":"),
         "eulerian": ("tab:green", "x", "-.")}
fig, axes = plt.subplots(2, 3, figsize=(12, 7.5))
for row, big in enumerate((False, True)):
    for col, field in enumerate(("v", "P", "theta")):
        ax = axes[row, col]
        for (b, form), pts in data.items():
            if b != big:
                continue
            c, mk, ls = style.get(form, ("grey", ".", "-"))
            ax.loglog([p[0] for p in pts], [p[1][col] for p in pts],
                      color=c, marker=mk, linestyle=ls, label=form,
                      markerfacecolor="none")
        pts = data.get((big, "total_lagrangian"))
        if pts:
            # slope 2 in h = 1 / (N - 1), i.e. -2/3 in N^3
            n0, e0 = pts[0][0], pts[0][1][col]
            ns = [p[0] for p in pts]
            ax.loglog(ns, [0.5 * e0 * (n / n0) ** (-2. / 3.) for n in ns],
                      color="grey", linewidth=0.8, label="order 2 in h")
        ax.set_title(f"{field}, U0 = {'0.02 m, to 5e-3 s' if big else '5e-4 m, to 1e-3 s'}",
                     fontsize=9)
        ax.set_xlabel("particles in the cube N^3")
        ax.set_ylabel("relative L2 error")
        ax.grid(True, which="both", alpha=0.3)
        if col == 0:
            ax.legend(fontsize=7)
fig.suptitle("Manufactured solution (§11.2), the forms of §4: error against "
             "particles (no wall times)\n" + header, fontsize=9)
fig.tight_layout()
fig.savefig(out, dpi=110)
print("wrote", out)
