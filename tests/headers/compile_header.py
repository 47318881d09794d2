#!/usr/bin/env python3
"""Compiles one public header alone, in a translation unit of its own, as one
language standard with -Wall -Wextra -Werror -pedantic (and for C,
-Wstrict-prototypes). The header is included twice to check its include guard.
With --use FILE, FILE is compiled instead (it includes what it needs).

usage: compile_header.py --std c99 --include-dir DIR (--header params.h | --use F) -- CC...
"""
import argparse
import os
import subprocess
import sys
import tempfile

WARNINGS = ["-Wall", "-Wextra", "-Werror", "-pedantic", "-Wundef"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--std", required=True, help="c99, c11, c++17, ...")
    ap.add_argument("--include-dir", required=True, help="folder holding marschner/")
    group = ap.add_mutually_exclusive_group(required=True)
    group.add_argument("--header", help="header name inside marschner/")
    group.add_argument("--use", help="a source file to compile as the unit instead")
    ap.add_argument("compiler", nargs="+", help="the compiler command, after --")
    a = ap.parse_args()

    cxx = a.std.startswith("c++") or a.std.startswith("gnu++")
    language = "c++" if cxx else "c"
    flags = WARNINGS + ([] if cxx else ["-Wstrict-prototypes"])
    with tempfile.TemporaryDirectory() as work:
        if a.use:
            unit = os.path.abspath(a.use)
        else:
            unit = os.path.join(work, "unit." + ("cpp" if cxx else "c"))
            with open(unit, "w") as f:
                f.write(f"#include <marschner/{a.header}>\n"
                        f"#include <marschner/{a.header}>\n"
                        "/* ISO C forbids an empty translation unit. */\n"
                        "typedef int marschner_header_test_unit;\n")
        cmd = [*a.compiler, f"-std={a.std}", *flags, "-I", a.include_dir, "-x", language,
               "-c", unit, "-o", os.path.join(work, "unit.o")]
        p = subprocess.run(cmd, capture_output=True, text=True)
    what = a.use or f"marschner/{a.header}"
    if p.returncode != 0:
        print(" ".join(cmd))
        print(p.stdout + p.stderr)
        print(f"FAIL: {what} does not compile alone as {a.std}")
        return 1
    print(f"{what} compiles alone as {a.std} with {' '.join(flags)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
