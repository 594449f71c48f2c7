#!/usr/bin/env python3
"""Mutation check: how many realistic single changes to the product code the test suite notices.

Debian has no C++ mutation tool, so the mutations are a catalog of exact text changes
(tests/mutation/catalog.json and its catalog_<area>.json fragments), each written to find a weakness: a threshold's comparison, an off-by-one in a
deadline or counter, the wrong one of two similar quantities, a dropped check or status, a series
coefficient, a sign. For each, in a scratch clone of HEAD with its own build tree, the runner applies the
change, rebuilds only the module's test executables, runs them, and restores the file:
  killed    a test failed (or the build refused the change: counted apart, as "compile error");
  survived  every test passed: a weakness, unless the catalog marks the mutant equivalent (with the reason).

  mutation_check.py [--module M ...] [--id ID ...] [--sample N [--seed S]] [--keep DIR] [--jobs J]
  mutation_check.py --check-stale     (no build: does every mutant's text still occur once?)

Prints the score per module and every survivor; writes the results as JSON beside the scratch build
(results.json). Not part of the per-stop CI (a full run rebuilds once per mutant); docs/reliability.md has
the last result and how long it took.
"""
import argparse
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def run(cmd, cwd=None, timeout=None):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def load_catalog(path):
    """The catalog, and beside it every catalog_<area>.json fragment (more "modules" and "mutations"),
    so that people adding mutants for different modules do not edit the same list."""
    with open(path) as f:
        catalog = json.load(f)
    folder = os.path.dirname(os.path.abspath(path))
    for name in sorted(os.listdir(folder)):
        if name.startswith("catalog_") and name.endswith(".json"):
            with open(os.path.join(folder, name)) as f:
                fragment = json.load(f)
            for key, module in fragment.get("modules", {}).items():
                if key in catalog["modules"]:
                    sys.exit(f"mutation_check: {name}: module {key} already defined")
                catalog["modules"][key] = module
            catalog["mutations"].extend(fragment.get("mutations", []))
    modules = catalog["modules"]
    ids = set()
    for m in catalog["mutations"]:
        if m["id"] in ids:
            sys.exit(f"mutation_check: duplicate id {m['id']}")
        ids.add(m["id"])
        if m["module"] not in modules:
            sys.exit(f"mutation_check: {m['id']}: unknown module {m['module']}")
    return catalog


def find_executable(build, name):
    for dirpath, _, files in os.walk(build):
        if name in files and os.access(os.path.join(dirpath, name), os.X_OK):
            return os.path.join(dirpath, name)
    return None


def run_tests(build, executables, timeout_s):
    """True when every executable passes."""
    for name in executables:
        exe = find_executable(build, name)
        if exe is None:
            raise RuntimeError(f"test executable {name} not built")
        try:
            r = run([exe, "--gtest_brief=1"], cwd=os.path.dirname(exe), timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return False, f"{name}: timeout after {timeout_s} s"
        if r.returncode != 0:
            failed = [l for l in r.stdout.splitlines() if l.startswith("[  FAILED  ]")]
            return False, f"{name}: {failed[0] if failed else 'exit ' + str(r.returncode)}"
    return True, ""


def check_stale(mutations):
    """A refactoring that moves or rewords the code under a mutant makes it stale; say which, quickly."""
    stale = 0
    for m in mutations:
        path = os.path.join(ROOT, m["file"])
        count = open(path).read().count(m["find"]) if os.path.isfile(path) else -1
        if count != 1:
            stale += 1
            where = "file missing" if count < 0 else f"text occurs {count} times"
            print(f"stale: {m['id']} ({m['file']}): {where}")
    print(f"mutation_check: {len(mutations) - stale} of {len(mutations)} mutants apply")
    return 1 if stale else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--catalog", default=os.path.join(ROOT, "tests", "mutation", "catalog.json"))
    ap.add_argument("--module", action="append", default=[])
    ap.add_argument("--id", action="append", default=[])
    ap.add_argument("--sample", type=int, default=0, help="only N mutants, drawn with --seed")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--keep", help="scratch folder to reuse (its build is kept between runs)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=int, default=300, help="seconds per test executable")
    ap.add_argument("--check-stale", action="store_true",
                    help="only check, in this tree and without building, that each mutant's text occurs "
                         "exactly once in its file and that its module's tests are named; exit 1 if not")
    args = ap.parse_args()

    catalog = load_catalog(args.catalog)
    modules = catalog["modules"]
    mutations = [m for m in catalog["mutations"]
                 if (not args.module or m["module"] in args.module) and (not args.id or m["id"] in args.id)]
    if args.sample:
        mutations = random.Random(args.seed).sample(mutations, min(args.sample, len(mutations)))
    if not mutations:
        sys.exit("mutation_check: no mutation selected")
    if args.check_stale:
        return check_stale(mutations)

    scratch = args.keep or tempfile.mkdtemp(prefix="cdpr-mutation-")
    src = os.path.join(scratch, "src")
    build = os.path.join(scratch, "build")
    head = run(["git", "rev-parse", "HEAD"], cwd=ROOT).stdout.strip()
    if os.path.isdir(src):
        run(["git", "fetch", "-q", ROOT, head], cwd=src)
        run(["git", "checkout", "-q", "--force", head], cwd=src)
    else:
        r = run(["git", "clone", "-q", "--no-hardlinks", ROOT, src])
        if r.returncode != 0:
            sys.exit(f"mutation_check: clone failed: {r.stderr}")
        run(["git", "checkout", "-q", head], cwd=src)
    if not os.path.isdir(build):
        r = run(["cmake", "-S", src, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                 "-DCDPR_BUILD_TESTS=ON", "-DCDPR_BUILD_BENCHMARKS=OFF"])
        if r.returncode != 0:
            sys.exit(f"mutation_check: configure failed: {r.stdout[-2000:]}{r.stderr[-2000:]}")

    def build_targets(targets):
        return run(["ninja", "-C", build, f"-j{args.jobs}"] + targets)

    # The unmutated code must build and pass, or every "killed" below would mean nothing.
    started = time.time()
    used_modules = sorted({m["module"] for m in mutations})
    for name in used_modules:
        targets = modules[name]["tests"]
        r = build_targets(targets)
        if r.returncode != 0:
            sys.exit(f"mutation_check: {name}'s tests do not build unmutated:\n{r.stdout[-3000:]}")
        ok, why = run_tests(build, targets, args.timeout)
        if not ok:
            sys.exit(f"mutation_check: {name}'s tests fail unmutated: {why}")
    print(f"mutation_check: baseline of {len(used_modules)} modules built and passing at {head[:10]} "
          f"({time.time() - started:.0f} s); {len(mutations)} mutants", flush=True)

    results = []
    for i, m in enumerate(mutations, 1):
        path = os.path.join(src, m["file"])
        with open(path) as f:
            original = f.read()
        count = original.count(m["find"])
        t0 = time.time()
        if count != 1:
            outcome, detail = "stale", f"the text to change occurs {count} times in {m['file']}"
        else:
            with open(path, "w") as f:
                f.write(original.replace(m["find"], m["replace"]))
            try:
                targets = modules[m["module"]]["tests"]
                r = build_targets(targets)
                if r.returncode != 0:
                    outcome, detail = "compile_error", "the change does not build"
                else:
                    ok, why = run_tests(build, targets, args.timeout)
                    outcome, detail = ("survived", "") if ok else ("killed", why)
            finally:
                with open(path, "w") as f:
                    f.write(original)
        if outcome == "survived" and m.get("equivalent"):
            outcome, detail = "equivalent", m["equivalent"]
        results.append({"id": m["id"], "module": m["module"], "outcome": outcome, "detail": detail,
                        "what": m["what"], "seconds": round(time.time() - t0, 1)})
        print(f"[{i}/{len(mutations)}] {m['id']:28} {outcome:13} {time.time() - t0:5.0f} s  {detail[:90]}",
              flush=True)
    # Leave the build matching the unmutated tree.
    build_targets([t for n in used_modules for t in modules[n]["tests"]])

    print("\nmodule            killed  survived  equivalent  compile_error  stale  score")
    total_killed = total_scored = 0
    for name in used_modules:
        rs = [r for r in results if r["module"] == name]
        c = {k: sum(r["outcome"] == k for r in rs) for k in
             ("killed", "survived", "equivalent", "compile_error", "stale")}
        scored = c["killed"] + c["survived"]
        total_killed += c["killed"]
        total_scored += scored
        score = f"{100.0 * c['killed'] / scored:5.1f} %" if scored else "   -"
        print(f"{name:17} {c['killed']:6} {c['survived']:9} {c['equivalent']:11} {c['compile_error']:14} "
              f"{c['stale']:6}  {score}")
    overall = 100.0 * total_killed / total_scored if total_scored else 0.0
    print(f"{'all':17} {total_killed:6} {total_scored - total_killed:9}{'':33}  {overall:5.1f} %")
    for r in results:
        if r["outcome"] in ("survived", "stale", "compile_error"):
            print(f"  {r['outcome']}: {r['id']} ({r['module']}): {r['what']}")
    for r in results:
        if r["outcome"] == "equivalent":
            print(f"  equivalent: {r['id']}: {r['detail']}")
    with open(os.path.join(scratch, "results.json"), "w") as f:
        json.dump({"head": head, "score_percent": overall, "results": results}, f, indent=1)
    print(f"\nresults: {os.path.join(scratch, 'results.json')} ({time.time() - started:.0f} s in all)")
    if not args.keep:
        shutil.rmtree(os.path.join(scratch, "src"), ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
