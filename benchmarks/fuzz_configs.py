#!/usr/bin/env python3
"""Fuzz gearopt's input handling with mutated copies of the shipped configs.

Each case takes one of configs/*.toml, applies 1-3 seeded mutations (extreme, negative, zero, NaN-like
or huge numbers, wrong types, deleted keys, unknown keys, duplicated sections or keys, garbage bytes,
truncation, and mutated relief files passed with --relief) and runs it through

    gearopt geometry CASE --out DIR          and
    gearopt ste CASE --positions 16 [--relief FILE] --out DIR

with a cheap FE mesh ([fem] refinement = 0.5 is added unless the case has an [fem] section), a per-run
timeout and one temporary GEAROPT_CACHE_DIR for the whole fuzz run (the FE compliance of a pair is built
once). Each run is checked against the README's promises:

  crash          the process died on a signal
  timeout        it ran longer than --timeout seconds
  internal       exit code 4 (an internal error: a bug, never a user's fault)
  exit-code      any exit code outside {0, 1, 2, 3, 4}
  non-finite     NaN, Infinity or null in a JSON number of geometry.json or ste.json
  json           an output JSON file missing or not valid JSON after exit 0
  unnamed-key    exit 2 whose message names neither a key written in the mutated file, nor a required
                 key that the file lacks, nor the file or flag itself
  left-behind    a failed run left its output folder, or any run left a `.partial-` staging folder

It prints the counts per outcome (exit codes, warnings) and per failure category, saves every failing
case (config, relief file, command, stdout, stderr) under --keep, and exits 1 on any failure.
A case is reproducible from (--seed, its index) alone, whatever --jobs.

Usage: python3 benchmarks/fuzz_configs.py [--binary build/release/gearopt] [--seed 1] [--count 1000]
       [--jobs 2] [--timeout 60] [--keep fuzz-failures] [--configs configs]
"""
import argparse
import collections
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import threading

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# Number replacements: the boundaries of IEEE doubles and 64-bit integers, signs, zeros, tiny and huge
# magnitudes, TOML's nan/inf, and values that only overflow when the program computes with them.
EXTREME_NUMBERS = ["0", "-0.0", "-1", "1", "1e300", "-1e300", "1e-300", "5e-324", "1e20", "1e-9", "1e9",
                   "nan", "+inf", "-inf", "9223372036854775807", "-9223372036854775808", "1.7976931348623157e308",
                   "0.5", "2", "1000", "1e6"]
# Values of the wrong type, and a value TOML itself rejects (out-of-range integer).
WRONG_TYPES = ['"text"', '""', "true", "false", "[1, 2]", "[]", "{ a = 1 }", "1979-05-27", "07:32:00",
               "18446744073709551616", '"1e3"']
UNKNOWN_KEYS = ["bogus_key", "torque", "sede", "teeth_count", "tip_mag", "refinment"]
STAGE_SECTIONS = {
    "fem": ["teeth", "across_elements", "flank_elements", "refinement", "flank_samples", "reference_depth_mm",
            "load_half_width_mm", "neighbour_teeth", "flank_grading", "cache"],
    "contact": ["positions", "tip_edge_radius_mm", "max_rigid_gap_mm"],
    "optimizer": ["population", "iterations", "seed", "sede", "crossover_probability"],
}
KEY_LINE = re.compile(r"^\s*([A-Za-z0-9_\-]+)\s*=\s*(.*?)\s*(#.*)?$")
SECTION_LINE = re.compile(r"^\s*\[([A-Za-z0-9_.\-]+)\]\s*(#.*)?$")


# ----------------------------------------------------------------------------------------------------
# Mutations of a config held as a list of lines.

def key_lines(lines):
    """(index, section, key, value) of every `key = value` line."""
    out, section = [], ""
    for i, line in enumerate(lines):
        m = SECTION_LINE.match(line)
        if m:
            section = m.group(1)
            continue
        m = KEY_LINE.match(line)
        if m:
            out.append((i, section, m.group(1), m.group(2)))
    return out


def section_starts(lines):
    return [(i, SECTION_LINE.match(l).group(1)) for i, l in enumerate(lines) if SECTION_LINE.match(l)]


def is_number(text):
    try:
        float(text.replace("_", ""))
        return True
    except ValueError:
        return text in ("nan", "inf", "+inf", "-inf")


def mutate_number(rng, lines):
    cands = [k for k in key_lines(lines) if is_number(k[3])]
    if not cands:
        return "number: none"
    i, sec, key, val = rng.choice(cands)
    kind = rng.random()
    if kind < 0.6:
        new = rng.choice(EXTREME_NUMBERS)
    elif kind < 0.8:
        new = repr(float(val) * rng.choice([-1.0, 1e-6, 1e6, 1.001, 0.999, 10.0, 0.1]))
    else:
        new = repr(rng.uniform(-2, 2) * 10 ** rng.randint(-12, 12))
    lines[i] = f"{key} = {new}"
    return f"number: [{sec}] {key} = {new}"


def mutate_type(rng, lines):
    i, sec, key, _ = rng.choice(key_lines(lines))
    new = rng.choice(WRONG_TYPES)
    lines[i] = f"{key} = {new}"
    return f"type: [{sec}] {key} = {new}"


def delete_key(rng, lines):
    i, sec, key, _ = rng.choice(key_lines(lines))
    del lines[i]
    return f"delete: [{sec}] {key}"


def add_unknown_key(rng, lines):
    starts = section_starts(lines)
    i, sec = rng.choice(starts) if starts and rng.random() < 0.8 else (-1, "(top)")
    key = rng.choice(UNKNOWN_KEYS)
    value = rng.choice(["1", "0.5", '"x"'])
    lines.insert(i + 1, f"{key} = {value}")
    return f"unknown key: [{sec}] {key}"


def duplicate(rng, lines):
    starts = section_starts(lines)
    if rng.random() < 0.5 and starts:
        k = rng.randrange(len(starts))
        begin = starts[k][0]
        end = starts[k + 1][0] if k + 1 < len(starts) else len(lines)
        lines.extend([""] + lines[begin:end])
        return f"duplicate section: [{starts[k][1]}]"
    i, sec, key, val = rng.choice(key_lines(lines))
    lines.insert(i + 1, f"{key} = {val}")
    return f"duplicate key: [{sec}] {key}"


def stage_section(rng, lines):
    sec = rng.choice(sorted(STAGE_SECTIONS))
    key = rng.choice(STAGE_SECTIONS[sec])
    val = rng.choice(EXTREME_NUMBERS + WRONG_TYPES[:4])
    existing = [s for s in section_starts(lines) if s[1] == sec]
    same = [k for k in key_lines(lines) if k[1] == sec and k[2] == key]
    if same:  # replace, not duplicate (a duplicate is its own mutation)
        lines[same[0][0]] = f"{key} = {val}"
    elif existing:
        lines.insert(existing[0][0] + 1, f"{key} = {val}")
    else:
        lines.extend(["", f"[{sec}]", f"{key} = {val}"])
    return f"stage: [{sec}] {key} = {val}"


def rename_section(rng, lines):
    starts = section_starts(lines)
    i, sec = rng.choice(starts)
    new = rng.choice(["pinon", "gears", "relief.wheel", "fem.sub", "Pair", ""])
    lines[i] = f"[{new}]"
    return f"section: [{sec}] -> [{new}]"


MUTATIONS = [(mutate_number, 8), (mutate_type, 3), (delete_key, 3), (add_unknown_key, 2), (duplicate, 2),
             (stage_section, 3), (rename_section, 1)]


def garbage(rng, data):
    """Byte-level damage on the encoded file: random bytes, invalid UTF-8, NUL, truncation."""
    kind = rng.randrange(4)
    pos = rng.randrange(len(data) + 1)
    if kind == 0:
        data = data[:pos] + bytes(rng.randrange(256) for _ in range(rng.randint(1, 16))) + data[pos:]
    elif kind == 1:
        data = data[:pos] + rng.choice([b"\xff\xfe", b"\xc3\x28", b"\x00", b"\xe2\x82"]) + data[pos:]
    elif kind == 2:
        data = data[:pos]
    else:
        data = data[:pos] + b"\n[" + data[pos:]
    return data, f"garbage: kind {kind} at byte {pos}"


# ----------------------------------------------------------------------------------------------------
# Relief files for `ste --relief`: a valid design inside the allowed ranges, then mutated.

def relief_values(geometry):
    """A valid linear relief for the pair of `geometry` (a geometry.json): mid-range starts, 10/5 um."""
    out = {}
    for gear in ("pinion", "gear"):
        ra = geometry[gear]["roll_angle_deg"]
        out[gear] = {"tip_start_roll_deg": 0.5 * (ra["pitch"] + ra["tip"]), "tip_mag_um": 10.0,
                     "root_start_roll_deg": 0.5 * (ra["sap"] + ra["pitch"]), "root_mag_um": 5.0}
    return out


def relief_file(rng, geometry, folder):
    values = relief_values(geometry)
    shape = "linear"
    notes = []
    for _ in range(rng.randint(1, 2)):
        gear = rng.choice(["pinion", "gear"])
        key = rng.choice(sorted(values[gear]))
        r = rng.random()
        if r < 0.6:
            values[gear][key] = rng.choice(EXTREME_NUMBERS)
        elif r < 0.75:
            values[gear][key] = rng.choice(WRONG_TYPES)
        elif r < 0.85:
            del values[gear][key]
        else:
            shape = rng.choice(["cubic", "", "Linear", "parabolic"])
        notes.append(f"relief: {gear}.{key} -> {values[gear].get(key, '(deleted)')}, type {shape}")
    if rng.random() < 0.5:
        path = os.path.join(folder, "relief.toml")
        text = f'[relief]\ntype = "{shape}"\n'
        for gear in ("pinion", "gear"):
            text += f"[relief.{gear}]\n" + "".join(f"{k} = {v}\n" for k, v in values[gear].items())
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    else:  # the result.json form; TOML literals become JSON where they can, else raw (invalid) text
        path = os.path.join(folder, "result.json")
        def js(v):
            if isinstance(v, float):
                return json.dumps(v)
            v = str(v)
            if v in ("nan", "+inf", "-inf"):
                return {"nan": "NaN", "+inf": "Infinity", "-inf": "-Infinity"}[v]
            return v
        body = ",".join(f'"{g}": {{' + ",".join(f'"{k}": {js(v)}' for k, v in values[g].items()) + "}"
                        for g in ("pinion", "gear"))
        # The base pair's geometry, as gearopt optimize records it: readers refuse a result of another pair.
        with open(path, "w", encoding="utf-8") as f:
            f.write(f'{{"geometry": {json.dumps(geometry)}, "relief": {{"type": "{shape}", {body}}}}}\n')
    notes.append("relief file " + os.path.basename(path))
    return path, notes


# ----------------------------------------------------------------------------------------------------
# Checks of one run.

def non_finite_paths(value, where=""):
    """Paths of null, NaN and ±Infinity numbers in parsed JSON (NaN/Infinity parsed to float)."""
    bad = []
    if isinstance(value, dict):
        for k, v in value.items():
            bad += non_finite_paths(v, f"{where}.{k}" if where else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            bad += non_finite_paths(v, f"{where}[{i}]")
    elif value is None or (isinstance(value, float) and not math.isfinite(value)):
        bad.append(f"{where} = {value}")
    return bad


def file_keys(text):
    """Key names and dotted paths written in the (possibly damaged) config text."""
    names, section = set(), ""
    for line in text.splitlines():
        m = SECTION_LINE.match(line)
        if m:
            section = m.group(1)
            names.update([section] + section.split("."))
            continue
        m = KEY_LINE.match(line)
        if m:
            names.update([m.group(1), f"{section}.{m.group(1)}" if section else m.group(1)])
    return names


def names_a_key(message, texts, required_keys, paths, flags):
    """True when an exit-2 message names what the user wrote: a key written in one of the input files
    (`texts`), a required key that a file lacks, a flag, or the file itself for file-level errors
    (syntax, not found, not JSON)."""
    if any(p in message for p in paths) and ("TOML syntax error" in message or "file not found" in message
                                             or "not valid JSON" in message):
        return True
    m = re.search(r"(\S+) is missing", message)
    if m and m.group(1).split(".")[-1] in required_keys:
        return True
    m = re.search(r": (\S+) = .* violates", message) or re.search(r": (\S+) (is|needs|must)", message)
    if m:
        key = m.group(1).strip("[]'\"")
        if key in flags:
            return True
        written = set().union(*(file_keys(t) for t in texts))
        if key in written or key.split(".")[-1] in written:
            return True
    return False


# ----------------------------------------------------------------------------------------------------

class Fuzzer:
    def __init__(self, args):
        self.args = args
        self.binary = os.path.abspath(args.binary)
        self.work = tempfile.mkdtemp(prefix="gearopt-fuzz-")
        self.env = dict(os.environ, GEAROPT_CACHE_DIR=os.path.join(self.work, "cache"))
        self.bases = {}
        cfg_dir = args.configs
        for name in sorted(os.listdir(cfg_dir)):
            if name.endswith(".toml") and name != "best_known.toml":  # best_known.toml: bench values, no case
                with open(os.path.join(cfg_dir, name), encoding="utf-8") as f:
                    self.bases[name] = f.read()
        self.required = set()
        for text in self.bases.values():
            self.required |= {k[2] for k in key_lines(text.splitlines())}
            self.required |= {s[1] for s in section_starts(text.splitlines())}
        self.required |= {"relief", "pinion", "gear", "type", "tip_start_roll_deg", "tip_mag_um", "root_start_roll_deg",
                          "root_mag_um"}
        self.geometries = {}
        self.lock = threading.Lock()
        self.outcomes = collections.Counter()
        self.failures = collections.Counter()
        self.failed_cases = []

    def base_geometry(self, name):
        with self.lock:
            if name in self.geometries:
                return self.geometries[name]
        folder = tempfile.mkdtemp(dir=self.work)
        path = os.path.join(folder, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.bases[name])
        subprocess.run([self.binary, "geometry", path, "--out", os.path.join(folder, "g")], env=self.env,
                       capture_output=True, timeout=self.args.timeout, check=True)
        with open(os.path.join(folder, "g", "geometry.json"), encoding="utf-8") as f:
            geo = json.load(f)
        with self.lock:
            self.geometries[name] = geo
        return geo

    def make_case(self, index, folder):
        rng = random.Random(f"{self.args.seed}:{index}")
        name = rng.choice(sorted(self.bases))
        lines = self.bases[name].splitlines()
        if not any(SECTION_LINE.match(l) and SECTION_LINE.match(l).group(1) == "fem" for l in lines):
            lines += ["", "[fem]", "refinement = 0.5"]  # cheap FE: keeps each run fast
        notes = [f"base {name}"]
        funcs, weights = zip(*MUTATIONS)
        for _ in range(rng.choices([1, 2, 3], [6, 3, 1])[0]):
            notes.append(rng.choices(funcs, weights)[0](rng, lines))
        data = ("\n".join(lines) + "\n").encode("utf-8")
        if rng.random() < 0.08:
            data, note = garbage(rng, data)
            notes.append(note)
        case_path = os.path.join(folder, "case.toml")
        with open(case_path, "wb") as f:
            f.write(data)
        relief = None
        if rng.random() < 0.25:
            relief, rnotes = relief_file(rng, self.base_geometry(name), folder)
            notes += rnotes
        return case_path, relief, notes

    def run_one(self, cmd, folder, out_dir, json_name, texts, paths, flags):
        """Runs one command; returns (outcome label, [failure categories], stdout, stderr)."""
        try:
            p = subprocess.run(cmd, cwd=folder, env=self.env, capture_output=True, timeout=self.args.timeout)
        except subprocess.TimeoutExpired as e:
            return "timeout", ["timeout"], e.stdout or b"", e.stderr or b""
        out, err = p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")
        fails = []
        rc = p.returncode
        if rc < 0:
            fails.append("crash")
        elif rc == 4:
            fails.append("internal")
        elif rc not in (0, 1, 2, 3):
            fails.append("exit-code")
        if rc == 0:
            try:
                with open(os.path.join(out_dir, json_name), encoding="utf-8") as f:
                    data = json.load(f)
                bad = non_finite_paths(data)
                if bad:
                    fails.append("non-finite")
                    err += "\n[fuzz] non-finite: " + "; ".join(bad[:10])
            except (OSError, ValueError) as e:
                fails.append("json")
                err += f"\n[fuzz] {json_name}: {e}"
        elif os.path.exists(out_dir):
            fails.append("left-behind")
        if rc == 2:
            msg = next((l for l in err.splitlines() if l.startswith("gearopt: error:")), err)
            if not names_a_key(msg, texts, self.required, paths, flags):
                fails.append("unnamed-key")
        staging = [e for e in os.listdir(folder) if ".partial-" in e]
        if staging:
            fails.append("left-behind")
            err += "\n[fuzz] staging folders left: " + ", ".join(staging)
        warned = "gearopt: warning:" in err
        label = f"exit {rc}" if rc >= 0 else f"signal {-rc}"
        return label + (" (warnings)" if warned and rc == 0 else ""), fails, out, err

    def case(self, index):
        folder = os.path.join(self.work, f"case{index:05d}")
        os.makedirs(folder)
        case_path, relief, notes = self.make_case(index, folder)
        with open(case_path, "rb") as f:
            case_text = f.read().decode("utf-8", "replace")
        runs = [("geometry", [self.binary, "geometry", case_path, "--out", os.path.join(folder, "geo")],
                 os.path.join(folder, "geo"), "geometry.json", [])]
        ste = [self.binary, "ste", case_path, "--positions", "16", "--out", os.path.join(folder, "ste")]
        flags = ["--positions"]
        if relief:
            ste += ["--relief", relief]
            flags.append("--relief")
        runs.append(("ste", ste, os.path.join(folder, "ste"), "ste.json", flags))
        texts = [case_text]
        if relief:
            with open(relief, "rb") as f:
                rtext = f.read().decode("utf-8", "replace")
            if relief.endswith(".json"):  # its keys, written as TOML lines for file_keys
                rtext = "[relief]\n" + "".join(f"{k} = 0\n" for k in re.findall(r'"(\w+)"\s*:', rtext))
            texts.append(rtext)
        results = []
        for name, cmd, out_dir, json_name, fl in runs:
            paths = [case_path] + ([relief] if relief and name == "ste" else [])
            label, fails, out, err = self.run_one(cmd, folder, out_dir, json_name, texts if name == "ste" else texts[:1],
                                                  paths, fl)
            results.append((name, cmd, label, fails, out, err))
        with self.lock:
            for name, cmd, label, fails, out, err in results:
                self.outcomes[f"{name}: {label}"] += 1
                for f in sorted(set(fails)):
                    self.failures[f"{name}: {f}"] += 1
            if any(r[3] for r in results):
                self.keep(index, folder, notes, results)
            if self.args.verbose:
                print(f"case {index}: {'; '.join(notes)}")
                for name, cmd, label, fails, out, err in results:
                    last = err.strip().splitlines()[-1:] or [""]
                    print(f"    {name}: {label} {','.join(fails)} {last[0][:160]}")
        shutil.rmtree(folder, ignore_errors=True)

    def keep(self, index, folder, notes, results):
        dest = os.path.join(self.args.keep, f"seed{self.args.seed}-case{index:05d}")
        shutil.rmtree(dest, ignore_errors=True)
        os.makedirs(dest)
        for f in ("case.toml", "relief.toml", "result.json"):
            if os.path.exists(os.path.join(folder, f)):
                shutil.copy(os.path.join(folder, f), dest)
        with open(os.path.join(dest, "report.txt"), "w", encoding="utf-8") as f:
            f.write("mutations:\n" + "".join(f"  {n}\n" for n in notes))
            for name, cmd, label, fails, out, err in results:
                shown = " ".join(c.replace(folder, ".") for c in cmd)
                f.write(f"\n$ {shown}\n{label}; failures: {', '.join(fails) or 'none'}\n--- stderr\n{err}\n")
        self.failed_cases.append((index, dest, notes, [(r[0], r[2], r[3]) for r in results if r[3]],
                                  [r[5].strip().splitlines()[-1:] for r in results if r[3]]))

    def run(self):
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.args.jobs) as pool:
            for fut in concurrent.futures.as_completed([pool.submit(self.case, i) for i in range(self.args.count)]):
                fut.result()
        shutil.rmtree(self.work, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "release", "gearopt"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per gearopt run")
    ap.add_argument("--keep", default="fuzz-failures", help="folder for the failing cases")
    ap.add_argument("--configs", default=os.path.join(ROOT, "configs"))
    ap.add_argument("--verbose", action="store_true", help="print every case and the last stderr line of its runs")
    args = ap.parse_args()
    if not os.access(args.binary, os.X_OK):
        print(f"fuzz_configs: {args.binary} is not an executable gearopt", file=sys.stderr)
        return 2
    fz = Fuzzer(args)
    fz.run()
    print(f"fuzz_configs: seed {args.seed}, {args.count} mutated configs, {2 * args.count} runs")
    print("outcomes:")
    for k, v in sorted(fz.outcomes.items()):
        print(f"  {k:34s} {v:6d}")
    if not fz.failures:
        print("failures: none")
        return 0
    print("failures:")
    for k, v in sorted(fz.failures.items()):
        print(f"  {k:34s} {v:6d}")
    print(f"failing cases (saved under {args.keep}/):")
    for index, dest, notes, fails, last in sorted(fz.failed_cases):
        print(f"  case {index}: {'; '.join(notes[1:])} [{notes[0]}]")
        for (name, label, cats), l in zip(fails, last):
            print(f"      {name}: {label}: {', '.join(cats)}: {l[0][:200] if l else ''}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
