#!/usr/bin/env python3
"""The DBC template expander on small templates whose expansion is written out by hand, its errors (each names
the line or the value), and the project's template at its highest winch count and one beyond it.

Usage: expand_dbc_test.py <expand_dbc.py> <docs/cdpr.dbc.in>
"""

import contextlib
import importlib.util
import io
import os
import re
import sys
import tempfile

FAILURES = []


def run(expander, template_text, *extra):
    """expand_dbc's main() in this process (one interpreter for every case): exit code, output, stderr."""
    with tempfile.TemporaryDirectory() as tmp:
        template = os.path.join(tmp, "t.dbc.in")
        out = os.path.join(tmp, "out.dbc")
        with open(template, "w", encoding="ascii") as f:
            f.write(template_text)
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            rc = expander.main(["expand_dbc.py", template, out, *extra])
        text = open(out, encoding="ascii").read() if rc == 0 else None
        return rc, text, err.getvalue()


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": " + detail))
    if not ok:
        FAILURES.append(name)


SMALL = """# a comment
WINCH_COUNT 2
BU_: Coordinator {winch_nodes}
VAL_TABLE_ Mode 1 "on" 0 "off" ;
BO_ 0 Sync: 1 Coordinator
 SG_ counter : 0|8@1+ (1,0) [0|255] "" {winches}
BEGIN_PER_WINCH
BO_ {16+n} Report_{n}: 1 Winch{n}
 SG_ mode : 0|1@1+ (1,0) [0|1] "" Coordinator

END_PER_WINCH
CM_ "{winch_count} winches";
BEGIN_PER_WINCH
VAL_ {16+n} mode {values:Mode} ;
END_PER_WINCH"""

SMALL_EXPANDED = """BU_: Coordinator Winch1 Winch2
VAL_TABLE_ Mode 1 "on" 0 "off" ;
BO_ 0 Sync: 1 Coordinator
 SG_ counter : 0|8@1+ (1,0) [0|255] "" Winch1,Winch2
BO_ 17 Report_1: 1 Winch1
 SG_ mode : 0|1@1+ (1,0) [0|1] "" Coordinator

BO_ 18 Report_2: 1 Winch2
 SG_ mode : 0|1@1+ (1,0) [0|1] "" Coordinator

CM_ "2 winches";
VAL_ 17 mode 1 "on" 0 "off" ;
VAL_ 18 mode 1 "on" 0 "off" ;"""


def main(argv):
    spec = importlib.util.spec_from_file_location("expand_dbc", argv[1])
    expander = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(expander)
    project_template = argv[2]
    rc, text, err = run(expander, SMALL)
    check("small template expands as written out", rc == 0 and text == SMALL_EXPANDED, err or repr(text))
    rc, text, err = run(expander, SMALL, "--winch-count", "3")
    check("--winch-count overrides WINCH_COUNT",
          rc == 0 and "BO_ 19 Report_3: 1 Winch3" in text and "Winch1,Winch2,Winch3" in text
          and 'CM_ "3 winches";' in text, err)

    errors = {
        "unknown placeholder": (SMALL.replace("{winch_count} winches", "{nodes}"), (), "t.dbc.in:12: unknown "
                                "placeholder {nodes}"),
        "{n} outside a block": (SMALL.replace('CM_ "{winch_count}', 'CM_ "{n}'), (), "t.dbc.in:12: {n} outside"),
        "unknown value table": (SMALL.replace("{values:Mode}", "{values:Gear}"), (), "t.dbc.in:14: {values:Gear}"),
        "unterminated block": (SMALL.rsplit("END_PER_WINCH", 1)[0], (), "t.dbc.in:13: BEGIN_PER_WINCH without"),
        "stray END": (SMALL.replace("BEGIN_PER_WINCH\nVAL_ {16+n} mode", "VAL_ 0 counter"), (),
                      "t.dbc.in:14: END_PER_WINCH without"),
        "nested block": (SMALL.replace("END_PER_WINCH\nCM_", "BEGIN_PER_WINCH\nCM_"), (), "t.dbc.in:11: "
                         "BEGIN_PER_WINCH inside the block of line 7"),
        "no WINCH_COUNT": (SMALL.replace("WINCH_COUNT 2\n", ""), (), "placeholder before WINCH_COUNT"),
        "WINCH_COUNT 0": (SMALL.replace("WINCH_COUNT 2", "WINCH_COUNT 0"), (), "WINCH_COUNT '0' is not a whole"),
        "--winch-count x": (SMALL, ("--winch-count", "x"), "--winch-count 'x' is not a whole number"),
        # Sync moved to id 18 is Report_2's id.
        "colliding ids": (SMALL.replace("BO_ 0 Sync", "BO_ 18 Sync"), (), "2 winches: Report_2 and Sync both get "
                          "id 0x12"),
        "beyond 11 bits": (SMALL.replace("{16+n}", "{2046+n}"), (), "2 winches: Report_2 gets id 0x800"),
    }
    for name, (text_, extra, expected) in errors.items():
        rc, _, err = run(expander, text_, *extra)
        check(f"error: {name}", rc != 0 and expected in err, f"exit {rc}, stderr {err!r}, expected {expected!r}")

    # The project's template: WinchFeedback_n (0x180 + n) reaches WinchSetpoint_1 (0x201) at n = 129, so 128
    # winches is the most the id plan holds (the node ids themselves are 8-bit signals).
    template_text = open(project_template, encoding="ascii").read()
    rc, text, err = run(expander, template_text, "--winch-count", "128")
    check("project template, 128 winches", rc == 0 and re.search(r"^BO_ 1920 WinchHeartbeat_128:", text, re.M),
          err)
    rc, _, err = run(expander, template_text, "--winch-count", "129")
    check("project template, 129 winches refused",
          rc != 0 and "WinchSetpoint_1 and WinchFeedback_129 both get id 0x201" in err, err)
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
