#!/usr/bin/env python3
"""Compiles main.rs with rustc against the built libmarschner and runs it.

rustc is called directly, not through cargo or meson's Rust support: there are
no crates to fetch, and the program links the shared library exactly as any
foreign caller would, by name, with the build folder on its run path.

usage: build_and_run.py RUSTC MAIN_RS LIBRARY OUT_DIR -- ARGS...
"""
import os
import subprocess
import sys


def main():
    if len(sys.argv) < 6 or sys.argv[5] != "--":
        print(__doc__)
        return 2
    rustc, source, library, out_dir = sys.argv[1:5]
    args = sys.argv[6:]
    libdir = os.path.dirname(os.path.abspath(library))
    os.makedirs(out_dir, exist_ok=True)
    exe = os.path.join(out_dir, "consumer-rust")
    cmd = [rustc, "--edition", "2021", "--crate-type", "bin", "--crate-name", "consumer_rust",
           "-D", "warnings", "-C", "opt-level=1", "-L", f"native={libdir}",
           "-C", f"link-arg=-Wl,-rpath,{libdir}", "-o", exe, source]
    print(" ".join(cmd), flush=True)
    built = subprocess.run(cmd)
    if built.returncode != 0:
        print("FAIL: rustc could not build the consumer")
        return 1
    return subprocess.run([exe, *args]).returncode


if __name__ == "__main__":
    sys.exit(main())
