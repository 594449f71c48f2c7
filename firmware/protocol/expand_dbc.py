#!/usr/bin/env python3
"""Expands the DBC template (docs/cdpr.dbc.in) into the protocol's DBC (docs/cdpr.dbc) for a number of winches.

The template is a DBC with the per-node message families written once. Its additions, all removed on output:
  # ...                          a template comment line
  WINCH_COUNT <n>                the number of winch nodes (1..n), once, before any per-winch block
  BEGIN_PER_WINCH / END_PER_WINCH   the lines between are repeated for n = 1 .. the winch count
  {n}, {<base>+n}                the node, and a per-node message id (inside a per-winch block only)
  {winch_count}                  the winch count
  {winches}, {winch_nodes}       Winch1,...,WinchN (signal receivers) and Winch1 ... WinchN (the BU_ line)
  {values:<Table>}               the value list of the template's VAL_TABLE_ <Table> (VAL_ lines name tables
                                 instead of repeating their values)
Any other {...} is an error with the line number, as is a winch count whose ids would collide or leave 11 bits.

Usage: expand_dbc.py <template> <out.dbc> [--winch-count N]   (N overrides the template's WINCH_COUNT)
Stdlib only: runs with any python3.
"""

import re
import sys

PLACEHOLDER = re.compile(r"\{([^{}]*)\}")
MAX_STANDARD_ID = 0x7FF


class TemplateError(Exception):
    pass


def parse_count(text, what):
    if not re.fullmatch(r"[0-9]+", text) or int(text) < 1:
        raise TemplateError(f"{what} '{text}' is not a whole number >= 1")
    return int(text)


def value_tables(lines):
    tables = {}
    for line in lines:
        m = re.match(r"VAL_TABLE_ (\w+) (.*) ;$", line)
        if m:
            tables[m.group(1)] = m.group(2)
    return tables


def substitute(line, lineno, path, count, node, tables):
    def one(match):
        key = match.group(0)
        inner = match.group(1)
        if inner == "winch_count":
            return str(count)
        if inner == "winches":
            return ",".join(f"Winch{i}" for i in range(1, count + 1))
        if inner == "winch_nodes":
            return " ".join(f"Winch{i}" for i in range(1, count + 1))
        if inner.startswith("values:"):
            if inner[7:] not in tables:
                raise TemplateError(f"{path}:{lineno}: {key}: no VAL_TABLE_ {inner[7:]} in the template")
            return tables[inner[7:]]
        per_node = re.fullmatch(r"(?:([0-9]+)\+)?n", inner)
        if per_node:
            if node is None:
                raise TemplateError(f"{path}:{lineno}: {key} outside BEGIN_PER_WINCH ... END_PER_WINCH")
            return str(int(per_node.group(1) or 0) + node)
        raise TemplateError(f"{path}:{lineno}: unknown placeholder {key}")

    return PLACEHOLDER.sub(one, line)


def expand(path, count_override=None):
    lines = open(path, encoding="ascii").read().split("\n")
    tables = value_tables(lines)
    count = None
    block = None  # (line number of BEGIN_PER_WINCH, [(lineno, line), ...]) while inside a block
    out = []
    for lineno, line in enumerate(lines, 1):
        if line.startswith("#"):
            continue
        if line.startswith("WINCH_COUNT"):
            if count is not None or out:
                raise TemplateError(f"{path}:{lineno}: WINCH_COUNT must come once, before the DBC")
            count = parse_count(line[len("WINCH_COUNT"):].strip(), f"{path}:{lineno}: WINCH_COUNT")
            if count_override is not None:
                count = count_override
            continue
        if line == "BEGIN_PER_WINCH":
            if block is not None:
                raise TemplateError(f"{path}:{lineno}: BEGIN_PER_WINCH inside the block of line {block[0]}")
            if count is None:
                raise TemplateError(f"{path}:{lineno}: BEGIN_PER_WINCH before WINCH_COUNT")
            block = (lineno, [])
            continue
        if line == "END_PER_WINCH":
            if block is None:
                raise TemplateError(f"{path}:{lineno}: END_PER_WINCH without BEGIN_PER_WINCH")
            for node in range(1, count + 1):
                out += [substitute(text, n, path, count, node, tables) for n, text in block[1]]
            block = None
            continue
        if block is not None:
            block[1].append((lineno, line))
        else:
            if count is None and PLACEHOLDER.search(line):
                raise TemplateError(f"{path}:{lineno}: placeholder before WINCH_COUNT")
            out.append(substitute(line, lineno, path, count, None, tables))
    if block is not None:
        raise TemplateError(f"{path}:{block[0]}: BEGIN_PER_WINCH without END_PER_WINCH")
    if count is None:
        raise TemplateError(f"{path}: no WINCH_COUNT line")
    check_ids(out, count)
    return "\n".join(out)


def check_ids(lines, count):
    seen = {}
    for line in lines:
        m = re.match(r"BO_ ([0-9]+) (\w+)", line)
        if not m:
            continue
        mid, name = int(m.group(1)), m.group(2)
        if mid > MAX_STANDARD_ID:
            raise TemplateError(f"{count} winches: {name} gets id {mid:#x}, beyond the 11-bit ids")
        if mid in seen:
            raise TemplateError(f"{count} winches: {name} and {seen[mid]} both get id {mid:#x}")
        seen[mid] = name


def main(argv):
    args = argv[1:]
    override = None
    if len(args) == 4 and args[2] == "--winch-count":
        args, text = args[:2], args[3]
        try:
            override = parse_count(text, "--winch-count")
        except TemplateError as e:
            sys.stderr.write(f"expand_dbc: {e}\n")
            return 2
    if len(args) != 2:
        sys.stderr.write(__doc__)
        return 2
    try:
        text = expand(args[0], override)
    except TemplateError as e:
        sys.stderr.write(f"expand_dbc: {e}\n")
        return 1
    with open(args[1], "w", encoding="ascii") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
