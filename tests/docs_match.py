#!/usr/bin/env python3
"""Docs that match the code (issue 25): every parameter path a document
names ("D - Time/End time", "E - Box/Face y+/Velocity", ...) in README.md,
doc/*.md and the prm files' comments exists in `alesph --print-parameters`,
and every value the README gives in the form `Name = value` is one the
parameter accepts.

    docs_match.py BUILD/alesph SOURCE_DIR
"""
import re
import subprocess
import sys
from pathlib import Path

binary, source = sys.argv[1], Path(sys.argv[2])
text = subprocess.run([binary, "--print-parameters"], capture_output=True,
                      text=True, check=True).stdout

# the full paths
paths, stack = {}, []
for line in text.splitlines():
    s = line.strip()
    if s.startswith("subsection "):
        stack.append(s[len("subsection "):].strip())
    elif s == "end":
        stack.pop()
    elif s.startswith("set "):
        name = s[4:].split("=")[0].strip()
        paths["/".join(stack + [name])] = True

sections = sorted({p.split("/")[0] for p in paths})
section_re = re.compile("(" + "|".join(re.escape(s) for s in sections) +
                        ")/")
files = [source / "README.md"] + sorted((source / "doc").glob("*.md")) + \
    sorted((source / "prm").glob("*.prm"))
missing = []
for f in files:
    content = f.read_text()
    if f.suffix == ".prm":  # comments only (the entries are parsed by runs)
        content = "\n".join(l for l in content.splitlines()
                            if l.strip().startswith("#"))
    content = re.sub(r"\s*\n\s*#?\s*", " ", content)  # lines rejoined
    for m in section_re.finditer(content):
        rest = content[m.start():m.start() + 200]
        known = [p for p in paths if rest.startswith(p)]
        if not known:
            missing.append((f.name, rest[:60]))

# "`Name = value`" in the README: the value is one the parameter accepts
# (checked by the application's own parser: --print-parameters --set)
wrong = []
readme = re.sub(r"\s*\n\s*", " ", (source / "README.md").read_text())
by_name = {}
for p in paths:
    by_name.setdefault(p.split("/")[-1], []).append(p)
tried = set()
for m in re.finditer(r"`([A-Za-z][A-Za-z' -]*[a-z]) = ([^`]+)`", readme):
    name, value = m.group(1).split("/")[-1].strip(), m.group(2).strip()
    if name not in by_name or (name, value) in tried:
        continue
    tried.add((name, value))
    accepted = any(
        subprocess.run([binary, "--print-parameters", "--set",
                        f"{p}={value}"], capture_output=True).returncode == 0
        for p in by_name[name])
    if not accepted:
        wrong.append((name, value))
print(f"parameters: {len(paths)}; files checked: {len(files)}")
for f, rest in missing:
    print(f"  {f}: names a parameter that does not exist: '{rest}...'")
for name, value in wrong:
    print(f"  README.md: `{name} = {value}`: the parameter refuses "
          f"'{value}'")
print(f"README choices checked: {len(tried)}")
ok = not missing and not wrong
print("every parameter and choice the documents name exists:",
      "yes" if ok else "no")
sys.exit(0 if ok else 1)
