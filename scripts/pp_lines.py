#!/usr/bin/env python3
"""Total preprocessed lines of all translation units of a build (g++ -E over compile_commands.json).

Usage: scripts/pp_lines.py build/release/compile_commands.json
Prints the 15 largest units and the total; a measure of how much header text the compiler parses.
"""
import json
import os
import shlex
import subprocess
import sys

db = json.load(open(sys.argv[1]))
total = 0
rows = []
for e in db:
    args = e.get("arguments") or shlex.split(e["command"])
    if os.path.basename(args[0]) == "ccache":
        args = args[1:]
    cmd, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a != "-c":
            cmd.append(a)
    r = subprocess.run(cmd + ["-E"], cwd=e["directory"], capture_output=True, text=True)
    n = r.stdout.count("\n")
    total += n
    rows.append((n, e["file"]))
rows.sort(reverse=True)
for n, f in rows[:15]:
    print(n, os.path.relpath(f))
print("translation units", len(rows), "total lines", total)
