"""What the command-line tests share: the binary under test (argv[1]), running it, recording
checks, and the one-line error contract."""
import os
import subprocess
import sys

FACET = os.path.abspath(sys.argv[1])
failures = []


def run(*args, stdin=None, timeout=300):
    return subprocess.run([FACET, *args], input=stdin, capture_output=True, text=True, timeout=timeout)


def check(name, cond, detail=""):
    print(("ok   " if cond else "FAIL ") + name + ("" if cond else ": " + detail))
    if not cond:
        failures.append(name)


def one_line_error(r):
    lines = r.stderr.strip().split("\n")
    return len(lines) == 1 and lines[0].startswith("facet: error: ")
