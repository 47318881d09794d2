#!/usr/bin/env python3
"""The shared library exports exactly the public API, each symbol at its version node.

Three sources must agree:
  - the public headers: every function declared `MARSCHNER_API ... marschner_x(`;
  - the version script: its nodes in order (a later node inherits the one it names),
    each with the names or glob patterns it makes global;
  - the library's dynamic symbol table and version definitions, read with readelf.

Fails if a defined dynamic symbol is not a declared public function (a leaked
internal name, with or without the prefix), if a declared function is not exported,
if a symbol sits at another version node than the script gives it, if the version
definitions differ from the script's nodes or parents, or if the SONAME is not the
expected one.
"""
import argparse
import fnmatch
import pathlib
import re
import subprocess
import sys

API_DECL = re.compile(r"\bMARSCHNER_API\b[^;{]*?\b(marschner_[A-Za-z0-9_]+)\s*\(", re.S)
NODE = re.compile(r"([A-Za-z_][A-Za-z0-9_.]*)\s*\{(.*?)\}\s*([A-Za-z_][A-Za-z0-9_.]*)?\s*;", re.S)


def strip_c_comments(text):
    return re.sub(r"/\*.*?\*/", " ", text, flags=re.S)


def public_functions(header_dir):
    names = set()
    for header in sorted(pathlib.Path(header_dir).glob("*.h")):
        names.update(API_DECL.findall(strip_c_comments(header.read_text())))
    return names


def parse_version_script(path):
    """Returns [(node, parent or None, [global patterns])] in file order."""
    text = re.sub(r"#[^\n]*", " ", strip_c_comments(pathlib.Path(path).read_text()))
    nodes = []
    for name, body, parent in NODE.findall(text):
        patterns = []
        section = None
        for token in re.split(r"[;\s]+", body):
            if token in ("global:", "local:"):
                section = token
            elif token and section == "global:":
                patterns.append(token)
        nodes.append((name, parent or None, patterns))
    return nodes


def expected_version(symbol, nodes):
    """ld gives an exact name precedence over any glob; among globs, the first node."""
    for name, _, patterns in nodes:
        if symbol in patterns:
            return name
    for name, _, patterns in nodes:
        if any(fnmatch.fnmatchcase(symbol, p) for p in patterns if any(c in p for c in "*?[")):
            return name
    return None


def readelf(*args):
    return subprocess.run(["readelf", "-W", *args], check=True, capture_output=True,
                          text=True).stdout


def exported_symbols(library):
    """{name: (version, is_default)} of every defined dynamic symbol but version nodes."""
    out = {}
    for line in readelf("--dyn-syms", library).splitlines():
        fields = line.split()
        if len(fields) < 8 or not fields[0].rstrip(":").isdigit():
            continue
        kind, bind, ndx, full = fields[3], fields[4], fields[6], fields[7]
        if ndx == "UND" or bind == "LOCAL":
            continue
        if kind == "OBJECT" and ndx == "ABS":
            continue  # the symbol that names a version node itself
        if "@@" in full:
            name, version, default = *full.split("@@", 1), True
        elif "@" in full:
            name, version, default = *full.split("@", 1), False
        else:
            name, version, default = full, None, True
        out[name] = (version, default)
    return out


def version_definitions(library):
    """[(node, parent or None)] from .gnu.version_d, without the BASE entry."""
    defs = []
    current = None
    for line in readelf("-V", library).splitlines():
        m = re.search(r"Flags: (\S+)\s+Index: \d+\s+Cnt: \d+\s+Name: (\S+)", line)
        if m:
            current = None if m.group(1) == "BASE" else [m.group(2), None]
            if current:
                defs.append(current)
            continue
        m = re.search(r"Parent 1: (\S+)", line)
        if m and current:
            current[1] = m.group(1)
    return [tuple(d) for d in defs]


def soname(library):
    m = re.search(r"\(SONAME\)\s+Library soname: \[([^\]]+)\]", readelf("-d", library))
    return m.group(1) if m else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--library", required=True)
    ap.add_argument("--version-script", required=True)
    ap.add_argument("--headers", required=True, help="folder of the public headers")
    ap.add_argument("--soname", required=True)
    a = ap.parse_args()

    errors = []
    declared = public_functions(a.headers)
    nodes = parse_version_script(a.version_script)
    exported = exported_symbols(a.library)
    if not declared:
        errors.append(f"no MARSCHNER_API function found in {a.headers}")
    if not nodes:
        errors.append(f"no version node found in {a.version_script}")

    for name in sorted(set(exported) - declared):
        errors.append(f"exported but not a public API function: {name}")
    for name in sorted(declared - set(exported)):
        errors.append(f"declared MARSCHNER_API but not exported: {name}")
    for name in sorted(set(exported) & declared):
        version, default = exported[name]
        want = expected_version(name, nodes)
        if want is None:
            errors.append(f"{name}: no global pattern of the version script covers it")
        elif version != want or not default:
            shown = f"{version}{'' if default else ' (not default)'}"
            errors.append(f"{name}: at version {shown}, the version script gives {want}")

    defined = version_definitions(a.library)
    scripted = [(name, parent) for name, parent, _ in nodes]
    if defined != scripted:
        errors.append(f"version definitions {defined} differ from the script's nodes {scripted}")

    got = soname(a.library)
    if got != a.soname:
        errors.append(f"SONAME is {got!r}, expected {a.soname!r}")

    for e in errors:
        print("FAIL:", e)
    if errors:
        return 1
    print(f"{len(exported)} symbols exported, all public and versioned "
          f"({', '.join(n for n, _ in scripted)}); SONAME {got}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
