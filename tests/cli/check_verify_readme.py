#!/usr/bin/env python3
"""The README's `facet verify` excerpt is what `facet verify` prints: every line of the excerpt
(but "...") is a line of the report, trailing spaces aside. .ci/run runs the full default sweep
once (`facet verify -q > REPORT`) and then this check; docs/testing.md.

usage: check_verify_readme.py REPORT README.md
"""
import sys


def excerpt(readme):
    lines, section, block = [], False, False
    for line in open(readme, encoding="utf-8").read().split("\n"):
        if line.startswith("## "):
            section = "facet verify" in line
        if not section:
            continue
        if line.startswith("```"):
            if block:
                break
            block = True
            continue
        if block and line and line != "...":
            lines.append(line.rstrip())
    return lines


report = {line.rstrip() for line in open(sys.argv[1], encoding="utf-8").read().split("\n")}
shown = excerpt(sys.argv[2])
if len(shown) <= 10:
    print("FAIL: the README's verify excerpt was not found (%d lines)" % len(shown))
    sys.exit(1)
missing = [line for line in shown if line not in report]
for line in missing:
    print("FAIL: README.md's verify excerpt has a line that facet verify does not print today:\n  " + line)
print("verify excerpt: %d of %d README lines are in the report" % (len(shown) - len(missing), len(shown)))
sys.exit(1 if missing else 0)
