#!/usr/bin/env python3
"""Checks that every Markdown table row a report prints stands in a document, in order.

usage: check_rows.py REPORT DOCUMENT

A report row matches the next document row (after the previous match) whose text cells are the
same and whose numbers agree to one unit in the last digit either prints (so the last digit of a
rounded number may flip between machines). Exits 1, naming the rows, when one is missing.
"""
import re
import sys

NUMBER = re.compile(r"[-+−]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def split(cell):
    """The cell's text with its numbers taken out, and the numbers with their last-digit units."""
    numbers = []
    for m in NUMBER.finditer(cell):
        text = m.group().replace("−", "-")
        mantissa, _, exponent = text.partition("e")
        decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
        unit = 10.0 ** (-decimals) * (10.0 ** int(exponent) if exponent else 1.0)
        numbers.append((float(text), unit))
    return NUMBER.sub("#", cell), numbers


def same(report_row, doc_row):
    a, b = cells(report_row), cells(doc_row)
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        (tx, nx), (ty, ny) = split(x), split(y)
        if tx != ty or len(nx) != len(ny):
            return False
        for (u, du), (v, dv) in zip(nx, ny):
            if abs(u - v) > 1.01 * max(du, dv) + 1e-12 * max(abs(u), abs(v)):
                return False
    return True


def main():
    report, document = (open(p, encoding="utf-8").read().splitlines() for p in sys.argv[1:3])
    rows = [l for l in report if l.startswith("|") and not set(l) <= set("|-: ")]
    table = [l for l in document if l.startswith("|")]
    at, missing = 0, []
    for row in rows:
        found = next((k for k in range(at, len(table)) if same(row, table[k])), None)
        if found is None:
            missing.append(row)
        else:
            at = found + 1
    for row in missing:
        print(f"not in {sys.argv[2]} (in order): {row}")
    print(f"{len(rows) - len(missing)} of {len(rows)} report rows stand in {sys.argv[2]}")
    sys.exit(1 if missing else 0)


if __name__ == "__main__":
    main()
