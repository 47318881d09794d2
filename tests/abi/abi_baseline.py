#!/usr/bin/env python3
"""Compares the built libmarschner with its committed ABI baseline, or rewrites it.

  check:  fails on ANY difference between the build and abi/ (functions, their
          parameter and return types, the layout of every public type they reach,
          enumerator values in the public headers, the SONAME). Says whether the
          difference is compatible (then regenerate the baseline in the same change)
          or incompatible (then the SONAME must change first).
  update: rewrites abi/ from the build; refuses an incompatible change that keeps
          the SONAME.

The baseline is two files: abi/libmarschner.abi, written by abidw from the library's
DWARF (so the library must be built with -g), and abi/libmarschner.enums, every
enumerator of the public headers with its value. Enums get their own file because
the API passes them as int32_t, so DWARF ties no enum to any exported function.

abidiff's exit code is a bit field (1 error, 2 usage error, 4 ABI change, 8
incompatible change), and its idea of "incompatible" is narrow: it reports a field
inserted in the middle of a struct as a mere change. So compatibility is decided
here by a stricter rule: the only compatible changes are added functions, added
enumerators, and fields appended to a struct that callers size with its leading
`size` member (abi/compatible-changes.abignore names them to abidiff). Anything
else abidiff still reports, and any enumerator removed or renumbered, is
incompatible.
"""
import argparse
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

ABIDW_FLAGS = [
    "--drop-private-types",      # only types defined in the public headers
    "--exported-interfaces-only",  # only what the dynamic symbol table exports
    "--no-corpus-path",          # no build-directory paths in the baseline
    "--no-comp-dir-path",
    "--no-show-locs",            # no line numbers: editing a comment changes nothing
    "--type-id-style", "hash",   # ids that do not shift when a type is added
]
ABIDIFF_BITS = {1: "ERROR", 2: "USAGE_ERROR", 4: "ABI_CHANGE", 8: "ABI_INCOMPATIBLE_CHANGE"}
SKIP = 77  # meson's exit code for a skipped test

ENUM = re.compile(r"\benum\s+(marschner_[A-Za-z0-9_]+)\s*\{(.*?)\}", re.S)
ENUMERATOR = re.compile(r"^\s*(MARSCHNER_[A-Z0-9_]+)\s*=\s*(-?(?:0x[0-9A-Fa-f]+|\d+))\s*$")


def decode(rc):
    bits = [name for bit, name in ABIDIFF_BITS.items() if rc & bit]
    return "+".join(bits) if bits else "no difference"


def has_dwarf(library):
    out = subprocess.run(["readelf", "-S", "-W", library], check=True, capture_output=True,
                         text=True).stdout
    return ".debug_info" in out


def abidw(library, headers, out_file):
    subprocess.run(["abidw", "--headers-dir", headers, *ABIDW_FLAGS, "--out-file", out_file,
                    library], check=True)


def abidiff(old, new, *extra):
    p = subprocess.run(["abidiff", *extra, old, new], capture_output=True, text=True)
    return p.returncode, (p.stdout + p.stderr).rstrip()


def corpus_soname(abi_file):
    return ET.parse(abi_file).getroot().get("soname")


def header_enums(headers):
    """{enum: {enumerator: value}} of every public enum; each value must be explicit."""
    enums = {}
    for header in sorted(pathlib.Path(headers).glob("*.h")):
        text = re.sub(r"/\*.*?\*/", " ", header.read_text(), flags=re.S)
        for name, body in ENUM.findall(text):
            values = {}
            for item in filter(str.strip, body.split(",")):
                m = ENUMERATOR.match(item)
                if not m:
                    raise SystemExit(f"FAIL: {header.name}: enum {name}: '{item.strip()}' has no "
                                     "explicit integer value (public enums are numbered "
                                     "explicitly and never renumbered)")
                values[m.group(1)] = int(m.group(2), 0)
            enums[name] = values
    return enums


def write_enums(enums, path):
    lines = ["# Every enumerator of the public headers: enum, name, value. Written by",
             "# scripts/update-abi-baseline.sh; values are never renumbered or reused."]
    for enum in sorted(enums):
        for name, value in sorted(enums[enum].items(), key=lambda kv: (kv[1], kv[0])):
            lines.append(f"{enum} {name} {value}")
    pathlib.Path(path).write_text("\n".join(lines) + "\n")


def read_enums(path):
    enums = {}
    for line in pathlib.Path(path).read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            enum, name, value = line.split()
            enums.setdefault(enum, {})[name] = int(value)
    return enums


def compare_enums(old, new):
    """Returns (incompatible, compatible) lists of human-readable differences."""
    broken, added = [], []
    for enum in sorted(set(old) | set(new)):
        o, n = old.get(enum, {}), new.get(enum, {})
        if enum not in new:
            broken.append(f"enum {enum} removed")
            continue
        if enum not in old:
            added.append(f"enum {enum} added")
            continue
        for name in sorted(set(o) | set(n)):
            if name not in n:
                broken.append(f"{enum}::{name} = {o[name]} removed")
            elif name not in o:
                added.append(f"{enum}::{name} = {n[name]} added")
            elif o[name] != n[name]:
                broken.append(f"{enum}::{name} renumbered from {o[name]} to {n[name]}")
    return broken, added


class Comparison:
    """The build against the baseline in base_dir."""

    def __init__(self, base_dir, library, headers, work):
        self.base_abi = os.path.join(base_dir, "libmarschner.abi")
        self.base_enums = os.path.join(base_dir, "libmarschner.enums")
        self.compat_rules = os.path.join(base_dir, "compatible-changes.abignore")
        self.new_abi = os.path.join(work, "libmarschner.abi")
        abidw(library, headers, self.new_abi)
        self.new_enums = header_enums(headers)

        self.exact_rc, self.exact_report = abidiff(self.base_abi, self.new_abi, "--harmless")
        self.compat_rc, self.compat_report = abidiff(
            self.base_abi, self.new_abi, "--no-added-syms", "--suppressions", self.compat_rules)
        self.enum_broken, self.enum_added = compare_enums(read_enums(self.base_enums),
                                                          self.new_enums)
        self.old_soname = corpus_soname(self.base_abi)
        self.new_soname = corpus_soname(self.new_abi)

    def tool_failed(self):
        return (self.exact_rc | self.compat_rc) & 3

    def identical(self):
        return (self.exact_rc == 0 and not self.enum_broken and not self.enum_added
                and self.old_soname == self.new_soname)

    def incompatible(self):
        return self.compat_rc != 0 or bool(self.enum_broken)

    def report(self):
        print(f"abidiff, every change (--harmless): exit {self.exact_rc} "
              f"({decode(self.exact_rc)})")
        if self.exact_report:
            print(self.exact_report)
        print(f"abidiff, less the changes this library declares compatible: exit "
              f"{self.compat_rc} ({decode(self.compat_rc)})")
        for line in self.enum_broken:
            print("enum, incompatible:", line)
        for line in self.enum_added:
            print("enum, compatible:", line)
        print(f"SONAME: baseline {self.old_soname}, build {self.new_soname}")


def check(a):
    if not has_dwarf(a.library):
        print(f"SKIP: {a.library} has no DWARF; configure with -Ddebug=true to compare its ABI")
        return SKIP
    with tempfile.TemporaryDirectory() as work:
        c = Comparison(a.baseline_dir, a.library, a.headers, work)
        if c.tool_failed():
            c.report()
            print("FAIL: abidiff itself failed (see above)")
            return 1
        if c.identical():
            print(f"ABI identical to the baseline ({c.new_soname})")
            return 0
        c.report()
        if c.incompatible() and c.old_soname == c.new_soname:
            print(f"FAIL: an incompatible ABI change that keeps the SONAME {c.new_soname}: "
                  "undo it, or bump soversion in libmarschner/meson.build, then run "
                  "scripts/update-abi-baseline.sh")
        elif c.incompatible():
            print(f"FAIL: incompatible ABI change with a new SONAME ({c.old_soname} -> "
                  f"{c.new_soname}): run scripts/update-abi-baseline.sh in this change")
        else:
            print("FAIL: a compatible ABI change: run scripts/update-abi-baseline.sh and "
                  "commit abi/ in the same change")
        return 1


def update(a):
    if not has_dwarf(a.library):
        print(f"{a.library} has no DWARF: build it with -g (-Ddebug=true)")
        return 1
    abi_file = os.path.join(a.baseline_dir, "libmarschner.abi")
    enums_file = os.path.join(a.baseline_dir, "libmarschner.enums")
    with tempfile.TemporaryDirectory() as work:
        if os.path.exists(abi_file) and os.path.exists(enums_file):
            c = Comparison(a.baseline_dir, a.library, a.headers, work)
            if c.tool_failed():
                c.report()
                print("abidiff failed; baseline left as it was")
                return 1
            if c.identical():
                print("ABI unchanged; baseline left as it was")
                return 0
            c.report()
            if c.incompatible() and c.old_soname == c.new_soname:
                print(f"Refused: incompatible change under the same SONAME {c.new_soname}; "
                      "bump soversion in libmarschner/meson.build first")
                return 1
            new_abi = c.new_abi
        else:
            new_abi = os.path.join(work, "libmarschner.abi")
            abidw(a.library, a.headers, new_abi)
        shutil.copyfile(new_abi, abi_file)
        write_enums(header_enums(a.headers), enums_file)
    print(f"Wrote {abi_file} and {enums_file}")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("command", choices=["check", "update"])
    ap.add_argument("--library", required=True, help="the built libmarschner.so.N.M.P")
    ap.add_argument("--headers", required=True, help="folder of the public headers")
    ap.add_argument("--baseline-dir", required=True, help="the abi/ folder")
    a = ap.parse_args()
    return check(a) if a.command == "check" else update(a)


if __name__ == "__main__":
    sys.exit(main())
