#!/usr/bin/env python3
"""Runs patchlight on every case of the bad-input corpus (cases.txt) and checks the contract.

For each case: the exit status is the expected one (1 bad input, 2 usage error; never a signal,
never a hang); stderr is exactly one line "patchlight: ..." containing the expected fragment;
stdout is empty; no output file appears; a file already at the output path keeps its bytes;
the scratch folder holds nothing new afterwards (no temporary file left behind).

Cases whose arguments name {out} run twice: once with nothing at {out}, once with a sentinel
file there. Usage: run_bad_inputs.py PATCHLIGHT [CASES] [--filter SUBSTRING] [--jobs N]
"""
import argparse
import concurrent.futures
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TIMEOUT_SECONDS = 60  # generous for a sanitizer build on 2 shared cores; a hang is far longer
SENTINEL = b"a good image the user cares about\n"


def parse_cases(path):
    cases = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            fields = [x.strip() for x in text.split("|")]
            if len(fields) != 4 or not fields[2].isdigit() or not fields[3]:
                sys.exit(f"{path}:{number}: expected 'file | arguments | status | fragment'")
            files = [] if fields[0] == "-" else fields[0].split()
            cases.append({"line": number, "files": files, "args": fields[1],
                          "status": int(fields[2]), "fragment": fields[3]})
    return cases


def snapshot(folder):
    state = {}
    for root, _, names in os.walk(folder):
        for name in names:
            full = os.path.join(root, name)
            with open(full, "rb") as f:
                state[os.path.relpath(full, folder)] = f.read()
    return state


def run_once(program, case, with_existing_output):
    """Returns a list of problems (empty: the case passed)."""
    problems = []
    with tempfile.TemporaryDirectory(prefix="patchlight-bad-") as tmp:
        for name in case["files"]:
            source = os.path.join(HERE, name)
            if os.path.isfile(source):
                shutil.copy(source, os.path.join(tmp, os.path.basename(name)))
        first = case["files"][0] if case["files"] else ""
        out = os.path.join(tmp, "out.png")
        if with_existing_output:
            with open(out, "wb") as f:
                f.write(SENTINEL)
        args = (case["args"].replace("{in}", first)
                .replace("{copy}", os.path.join(tmp, os.path.basename(first)))
                .replace("{out}", out).replace("{tmp}", tmp))
        before = snapshot(tmp)
        corpus_before = snapshot(HERE) if "{in}" in case["args"] else None
        try:
            result = subprocess.run([program] + shlex.split(args), cwd=HERE,
                                    capture_output=True, timeout=TIMEOUT_SECONDS)
        except subprocess.TimeoutExpired:
            return [f"hung: no exit within {TIMEOUT_SECONDS} s"]
        if result.returncode < 0:
            problems.append(f"killed by signal {-result.returncode}")
        elif result.returncode != case["status"]:
            problems.append(f"exit status {result.returncode}, expected {case['status']}")
        stderr = result.stderr.decode("utf-8", "replace")
        lines = stderr.split("\n")
        if len(lines) != 2 or lines[1] != "" or not lines[0].startswith("patchlight: "):
            problems.append(f"stderr is not one line 'patchlight: ...': {stderr!r}")
        if case["fragment"] not in stderr:
            problems.append(f"stderr lacks {case['fragment']!r}: {stderr!r}")
        if result.stdout:
            problems.append(f"stdout is not empty: {result.stdout[:200]!r}")
        after = snapshot(tmp)
        for name in sorted(set(after) - set(before)):
            problems.append(f"left a file behind: {name}")
        for name in sorted(set(before) & set(after)):
            if before[name] != after[name]:
                problems.append(f"changed an existing file: {name}")
        for name in sorted(set(before) - set(after)):
            problems.append(f"removed an existing file: {name}")
        if corpus_before is not None and snapshot(HERE) != corpus_before:
            problems.append("changed the corpus folder")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("program")
    parser.add_argument("cases", nargs="?", default=os.path.join(HERE, "cases.txt"))
    parser.add_argument("--filter", default="")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    options = parser.parse_args()
    program = os.path.abspath(options.program)
    cases = [c for c in parse_cases(options.cases)
             if options.filter in c["args"] or options.filter in " ".join(c["files"])]
    runs = [(case, existing) for case in cases
            for existing in ([False, True] if "{out}" in case["args"] else [False])]
    # The runs are independent (each has its own scratch folder): one per core.
    with concurrent.futures.ThreadPoolExecutor(max_workers=options.jobs) as pool:
        results = list(pool.map(lambda r: run_once(program, r[0], r[1]), runs))
    failures = 0
    for (case, existing), problems in zip(runs, results):
        if problems:
            failures += 1
            where = f"cases.txt:{case['line']}: patchlight {case['args']}"
            if existing:
                where += " (with an existing output file)"
            print(f"FAIL {where}")
            for p in problems:
                print(f"     {p}")
    print(f"{len(cases)} bad-input cases, {failures} failed runs")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
