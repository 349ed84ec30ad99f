#!/usr/bin/python3
"""G - Output/Format = hdf5 (issue 25): the HDF5 + XDMF output holds what
the VTU output of the same run holds, its series names exactly the files
that exist, a resumed run continues it, a killed run leaves only complete
files, and scripts/render.py draws it (where ParaView is installed).

    hdf5_output.py ALESPH MPIEXEC SCRIPTS_DIR WORK_DIR

1. fields: for three small runs (the twisting column M1 on 2 ranks; the
   stretching bar, ALE with thermo-plasticity, and the manufactured scene,
   which has dummy particles, on 1 rank), each once with Format = vtu and
   once with hdf5, a few outputs each: monitors.csv the same bytes; the
   output times the same; at every output time the same field names, and
   the HDF5 points and fields (doubles) rounded to float equal to the VTU's
   (which deal.II writes as Float32) exactly; solution.xdmf names exactly
   the .h5 files in the directory, each of which opens, and no temporary is
   left.
2. resume: 4 steps with a checkpoint, then --resume to step 8, against a
   straight run of 8 steps: the same XDMF series (file names, times) and
   the same fields at the last time, to the bit.
3. kill: a 2-rank run writing at every step, SIGKILLed (the process group:
   mpirun and both ranks) four times, twice as soon as a temporary .h5.tmp
   is seen (mid-write) and twice at a fixed delay; every .h5 named in
   solution.xdmf exists and opens with h5py with every field complete, and
   every .h5 under a final name does too (a torn file would be under its
   temporary name, solution_NNNN.h5.tmp, only).
4. a bad Format is refused (exit 2, the usual message); hdf5 on more
   ranks than the particles fill (a rank with none) writes every particle
   once.
5. render: scripts/render.py on an hdf5 and a vtu run gives a non-empty PNG
   if pvbatch and xvfb-run are installed (skipped with a note if not).
"""
import glob
import os
import shutil
import signal
import subprocess
import sys
import time

try:
    import h5py
    import numpy as np
except ImportError as e:
    sys.exit("hdf5_output.py needs numpy and h5py (Debian's python3-numpy, "
             "python3-h5py): %s" % e)

alesph, mpiexec, scripts, work = sys.argv[1:5]
sys.path.insert(0, scripts)
from read_hdf5 import output_times, read_hdf5  # noqa: E402
from read_vtu import read_vtu  # noqa: E402

prm_dir = os.path.join(os.path.dirname(os.path.abspath(scripts)), "prm")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failed = 0


def check(ok, what):
    global failed
    failed += not ok
    print("%-72s %s" % (what, "ok" if ok else "FAILED"))
    return ok


def command(ranks, prm, out, sets):
    cmd = ([mpiexec, "-np", str(ranks)] if ranks > 1 else []) + [alesph]
    cmd += ([os.path.join(prm_dir, prm)] if prm else [])
    cmd += ["--set", "G - Output/Directory=" + out]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def run(ranks, prm, out, sets, expect=0, extra=()):
    r = subprocess.run(command(ranks, prm, out, sets) + list(extra),
                       capture_output=True, text=True)
    if r.returncode != expect:
        print(r.stdout[-3000:], r.stderr[-3000:])
    return r


def first_dt(ranks, prm, sets):
    """The first time step of a run (a probe of one step, no output)."""
    out = os.path.join(work, "probe")
    run(ranks, prm, out, sets + ["D - Time/Maximum steps=1",
                                 "G - Output/Write VTU=false"])
    rows = open(os.path.join(out, "monitors.csv")).read().splitlines()
    return float(rows[2].split(",")[2])


def vtu_series(directory):
    """[(time, {name: array})] of solution.pvd, the pieces joined in rank
    order (the HDF5 file's order)."""
    import xml.etree.ElementTree as ET
    series = []
    for ds in ET.parse(os.path.join(directory, "solution.pvd")).iter(
            "DataSet"):
        pvtu = ET.parse(os.path.join(directory, ds.get("file"))).getroot()
        pieces = [read_vtu(os.path.join(directory, p.get("Source")))
                  for p in pvtu.iter("Piece")]
        data = {k: np.concatenate([p[k] for p in pieces])
                for k in pieces[0]
                if k not in ("CYCLE", "TIME", "connectivity", "offsets",
                             "types")}
        data["points"] = data.pop("Points")
        series.append((float(ds.get("timestep")), data))
    return series


def h5_complete(path, n=None):
    """The file opens with h5py and every dataset has n rows (n of its
    nodes if None): a complete deal.II HDF5 output."""
    try:
        with h5py.File(path, "r") as f:
            rows = f["nodes"].shape[0] if n is None else n
            names = set(f)
            return ({"nodes", "cells", "velocity"} <= names and
                    all(f[k].shape[0] == rows and
                        np.array(f[k]).shape[0] == rows for k in f))
    except Exception as e:  # an h5py or HDF5 error: not a complete file
        print("   ", path, ":", e)
        return False


def check_series(directory, label):
    """solution.xdmf names exactly the .h5 files that exist, each complete,
    and no temporary is left."""
    named = [os.path.basename(f) for _, f in output_times(directory)]
    files = sorted(os.path.basename(f)
                   for f in glob.glob(os.path.join(directory, "*.h5")))
    check(sorted(named) == files and len(named) == len(set(named)),
          "%s: solution.xdmf names exactly the %d .h5 files" %
          (label, len(files)))
    check(all(h5_complete(os.path.join(directory, f)) for f in files),
          "%s: every .h5 opens with h5py, every field complete" % label)
    check(not glob.glob(os.path.join(directory, "*.tmp*")),
          "%s: no temporary file left" % label)


def section(what, function, *args):
    """Run one part of the test; an exception (a file that should be there
    and is not, say) is one failed check, and the other parts still run."""
    try:
        function(*args)
    except Exception as e:
        check(False, "%s: %s: %s" % (what, type(e).__name__, e))


def same_as_vtu(name, ranks, prm, sets):
    """1. The same fields as the VTU output of the same run."""
    dt = first_dt(ranks, prm, sets)
    sets = sets + ["D - Time/Maximum steps=7",
                   "G - Output/Output interval=%.17g" % (1.9 * dt)]
    dirs = {}
    for fmt in ("vtu", "hdf5"):
        dirs[fmt] = os.path.join(work, name + "_" + fmt)
        r = run(ranks, prm, dirs[fmt], sets + ["G - Output/Format=" + fmt])
        check(r.returncode == 0, "%s (%d rank%s), %s: exit 0" %
              (name, ranks, "s" if ranks > 1 else "", fmt))
    label = "%s hdf5" % name
    check_series(dirs["hdf5"], label)
    mon = [open(os.path.join(d, "monitors.csv"), "rb").read()
           for d in dirs.values()]
    check(mon[0] == mon[1], "%s: monitors.csv the same as with vtu" % label)
    vtu = vtu_series(dirs["vtu"])
    h5 = output_times(dirs["hdf5"])
    check(len(vtu) == len(h5) >= 3 and
          all(abs(a[0] - b[0]) <= 1e-5 * abs(a[0]) for a, b in zip(vtu, h5)),
          "%s: %d output times, those of the .pvd" % (label, len(h5)))
    same_names = same_values = True
    for k, (t, v) in enumerate(vtu):
        _, d = read_hdf5(dirs["hdf5"], index=k)
        if set(d) != set(v):
            same_names = False
            print("    fields: hdf5", sorted(d), "vtu", sorted(v))
            continue
        for f in d:
            if not np.array_equal(d[f].astype(np.float32),
                                  v[f].astype(np.float32)):
                same_values = False
                print("    %s at output %d: max difference %g" %
                      (f, k, np.max(np.abs(d[f] - v[f]))))
    check(same_names, "%s: the same fields as the VTU (%s)" %
          (label, ",".join(sorted(set(d) - {"points"}))))
    check(same_values, "%s: points and fields equal the VTU's (float)" %
          label)


def resume():
    """2. --resume continues the same XDMF series."""
    sets = ["A - Scene/Resolution=M1", "G - Output/Format=hdf5"]
    dt = first_dt(1, None, sets)
    sets += ["G - Output/Output interval=%.17g" % (1.9 * dt),
             "J - Checkpoint/Interval=%.17g" % (3.5 * dt)]
    straight = os.path.join(work, "resume_straight")
    resumed = os.path.join(work, "resume_resumed")
    run(1, None, straight, sets + ["D - Time/Maximum steps=8"])
    r1 = run(1, None, resumed, sets + ["D - Time/Maximum steps=5"])
    r2 = run(1, None, resumed, sets + ["D - Time/Maximum steps=8"],
             extra=["--resume"])
    check(r1.returncode == 0 and r2.returncode == 0 and
          "resumed from" in r2.stdout,
          "resume: the run resumes from its checkpoint")
    check_series(resumed, "resume")
    a, b = output_times(straight), output_times(resumed)
    check([os.path.basename(f) for _, f in a] ==
          [os.path.basename(f) for _, f in b] and
          [t for t, _ in a] == [t for t, _ in b] and len(a) >= 4,
          "resume: the XDMF series of the straight run (%d times)" % len(a))
    _, da = read_hdf5(straight)
    _, db = read_hdf5(resumed)
    check(set(da) == set(db) and
          all(np.array_equal(da[k], db[k]) for k in da),
          "resume: the last output equal to the bit")


def kill():
    """3. SIGKILL: only complete files, an XDMF naming only existing ones."""
    sets = ["A - Scene/Scene=box", "E - Box/Particles per direction=24,24,24",
            "E - Box/Lower corner=0,0,0", "E - Box/Upper corner=1,1,1",
            "G - Output/Format=hdf5", "D - Time/Maximum steps=100000"]
    dt = first_dt(2, None, sets)
    sets += ["G - Output/Output interval=%.17g" % (0.01 * dt)]
    temporaries = 0
    # kills 0 and 2 as soon as a temporary .h5.tmp is seen (mid-write),
    # 1 and 3 at a fixed delay after the first outputs (anywhere)
    for k, delay in enumerate([None, 0.13, None, 0.71]):
        out = os.path.join(work, "kill_%d" % k)
        p = subprocess.Popen(command(2, None, out, sets),
                             stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL,
                             start_new_session=True)
        deadline = time.time() + 60
        while (len(glob.glob(os.path.join(out, "*.h5"))) < 2 + k and
               time.time() < deadline and p.poll() is None):
            time.sleep(0.01)
        if delay is None:
            while (not glob.glob(os.path.join(out, "*.h5.tmp")) and
                   time.time() < deadline and p.poll() is None):
                time.sleep(0.001)
        else:
            time.sleep(delay)
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        named = [f for _, f in output_times(out)]
        finals = glob.glob(os.path.join(out, "*.h5"))
        temporaries += len(glob.glob(os.path.join(out, "*.h5.tmp")))
        check(len(named) >= 1 and all(os.path.isfile(f) for f in named),
              "kill %d: the %d .h5 files named in solution.xdmf exist" %
              (k, len(named)))
        check(all(h5_complete(f, 24 ** 3) for f in finals),
              "kill %d: all %d .h5 under a final name open, complete" %
              (k, len(finals)))
    print("    (%d of the 4 kills left a temporary .h5.tmp: killed "
          "mid-write)" % temporaries)


def bad_value():
    """4. A bad value is refused."""
    r = run(1, None, os.path.join(work, "bad"), ["G - Output/Format=hdf6"],
            expect=2)
    check(r.returncode == 2 and "parameter 'G - Output/Format' has value "
          "'hdf6'; allowed: vtu | hdf5" in r.stdout + r.stderr,
          "Format = hdf6: refused, exit 2")
    # a rank without a particle (8 particles on 3 ranks; deal.II's
    # write_hdf5_parallel could not write that, and the run was refused
    # before the output wrote the particle arrays itself): it writes its
    # part of nothing, and the file holds every particle once
    out = os.path.join(work, "empty_rank")
    r = run(3, None, out, ["A - Scene/Scene=box",
                           "E - Box/Particles per direction=2,2,2",
                           "G - Output/Format=hdf5",
                           "D - Time/Maximum steps=2"])
    check(r.returncode == 0, "hdf5 with a rank that owns no particle: exit 0")
    check_series(out, "empty rank")
    ids = [sorted(read_hdf5(out, index=k)[1]["particle_id"].tolist())
           for k in range(len(output_times(out)))]
    check(len(ids) >= 2 and all(i == list(range(8)) for i in ids),
          "empty rank: every output holds the 8 particles once")


def render():
    """5. scripts/render.py (ParaView), where installed."""
    pvbatch, xvfb = shutil.which("pvbatch"), shutil.which("xvfb-run")
    if not (pvbatch and xvfb):
        print("render.py: skipped (pvbatch or xvfb-run is not installed: "
              "apt-get install paraview xvfb)")
        return
    for fmt in ("hdf5", "vtu"):
        png = os.path.join(work, "render_%s.png" % fmt)
        # (pvbatch now and then aborts with "bad X server connection" at
        # its first window, 1 run in ~6 here, with xvfb-run -a and with an
        # Xvfb server started beforehand alike; cause not found: try again)
        for attempt in range(5):
            r = subprocess.run([xvfb, "-a", pvbatch,
                                os.path.join(scripts, "render.py"),
                                os.path.join(work, "twisting_column_" + fmt),
                                "velocity", png, "320", "240"],
                               capture_output=True, text=True)
            if r.returncode == 0 or "bad X server connection" not in r.stderr:
                break
            print("    (pvbatch: bad X server connection, again)")
        ok = (r.returncode == 0 and os.path.isfile(png) and
              open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n" and
              os.path.getsize(png) > 1000)
        if not ok:
            print(r.stdout[-2000:], r.stderr[-2000:])
        check(ok, "render.py on the %s run: a non-empty PNG" % fmt)


for case in [
        ("twisting_column", 2, None, ["A - Scene/Resolution=M1"]),
        ("stretching_bar", 1, "stretching_bar.prm", []),
        ("manufactured", 1, "manufactured.prm", [])]:
    section(case[0], same_as_vtu, *case)
section("resume", resume)
section("kill", kill)
section("bad value", bad_value)
section("render", render)

print("hdf5_output: %s" % ("all checks passed" if not failed else
                            "%d checks FAILED" % failed))
sys.exit(1 if failed else 0)
