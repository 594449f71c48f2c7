#!/usr/bin/env python3
"""Prints why each skipped CTest test skipped, so a skip is never mistaken for a pass in CI's output.

  skip_reasons.py CTEST_CONSOLE_OUTPUT BUILD_DIR

CTest lists skipped tests under "The following tests did not run:" but keeps their output only in
Testing/Temporary/LastTest.log; this joins the two. GoogleTest's own banner lines are left out.
"""
import re
import sys

BOILERPLATE = re.compile(r"^(\[[ =A-Z-]+\]|Running main\(\)|Note: Google Test filter|$)")


def skipped_tests(console_text):
    names, listing = [], False
    for line in console_text.splitlines():
        if line.startswith("The following tests did not run:"):
            listing = True
            continue
        m = re.match(r"^\s+\d+ - (\S+) \(Skipped\)", line)
        if listing and m:
            names.append(m.group(1))
        elif listing and line.strip() and not m:
            listing = False
    return names


def outputs(log_text):
    result = {}
    for block in log_text.split("\n----------------------------------------------------------\n\n"):
        m = re.search(r"^\d+/\d+ Test: (\S+)$", block, re.M)
        out = re.search(r"^Output:\n-+\n(.*?)<end of output>", block, re.M | re.S)
        if m and out:
            result[m.group(1)] = out.group(1)
    return result


def main():
    console = open(sys.argv[1], errors="replace").read()
    log = open(f"{sys.argv[2]}/Testing/Temporary/LastTest.log", errors="replace").read()
    names = skipped_tests(console)
    if not names:
        print("skipped tests: none")
        return
    found = outputs(log)
    print(f"skipped tests: {len(names)}, each with its reason:")
    for name in names:
        reason = [l.strip() for l in found.get(name, "").splitlines() if not BOILERPLATE.match(l.strip())]
        print(f"  {name}: {' / '.join(reason[-3:]) if reason else '(no output: see LastTest.log)'}")


if __name__ == "__main__":
    main()
