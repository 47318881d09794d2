#!/usr/bin/env python3
"""Fails if a public header is missing from the header tests' list, or the list
names a header that does not exist.

usage: list_complete.py HEADER_DIR NAME...
"""
import os
import sys


def main():
    folder, listed = sys.argv[1], set(sys.argv[2:])
    present = {f for f in os.listdir(folder) if f.endswith(".h")}
    missing, stale = sorted(present - listed), sorted(listed - present)
    for name in missing:
        print(f"FAIL: {name} is public but not in tests/headers/meson.build's header_names")
    for name in stale:
        print(f"FAIL: header_names lists {name}, which is not in {folder}")
    if missing or stale:
        return 1
    print(f"{len(present)} public headers, all tested")
    return 0


if __name__ == "__main__":
    sys.exit(main())
