#!/usr/bin/env python3
"""The README's C program and its commands for an install in a folder of one's own,
run as the README writes them (README.md, "Using it from C").

The library is installed for real into a scratch prefix: a build of the core
configured with `--prefix` (the README's meson commands, with the build folder
outside the source tree and the optional parts left out to save time). Then, with
no LD_LIBRARY_PATH or PKG_CONFIG_PATH from the caller, in a scratch folder holding
the README's prog.c:
- the block with the run path builds and runs it, and the program loads the
  installed library;
- the block with LD_LIBRARY_PATH runs it too, with the same output;
- the failures the README describes happen: without PKG_CONFIG_PATH pkg-config
  does not find marschner (unless one is installed system-wide), and without the
  run path or LD_LIBRARY_PATH the program stops with "libmarschner.so.1: cannot
  open shared object file".
Usage: readme_consumer.py SOURCE_DIR
"""
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77


def blocks_of_c_section(readme):
    start = readme.index("## Using it from C\n")
    end = readme.index("\n## ", start + 1)
    return re.findall(r"```(\w*)\n(.*?)```", readme[start:end], re.S)


def one_block(blocks, language, marker):
    found = [body for lang, body in blocks if lang == language and marker in body]
    if len(found) != 1:
        raise SystemExit(f"FAIL: README.md's C section has {len(found)} {language} blocks "
                         f"containing {marker!r}, not one")
    return found[0]


def run(cmd, cwd, env, shell=False):
    args = ["bash", "-euo", "pipefail", "-c", cmd] if shell else cmd
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True)


def must(p, what):
    if p.returncode != 0:
        raise SystemExit(f"FAIL: {what} exited {p.returncode}\nstdout:\n{p.stdout}\n"
                         f"stderr:\n{p.stderr}")
    return p


def printed_s(stdout, what):
    m = re.search(r"^S = (\S+) (\S+) (\S+) 1/sr$", stdout, re.M)
    if not m:
        raise SystemExit(f"FAIL: {what} printed no 'S = R G B 1/sr' line: {stdout!r}")
    values = [float(x) for x in m.groups()]
    if not all(math.isfinite(v) and v > 0 for v in values):
        raise SystemExit(f"FAIL: {what} printed S = {values}, not three positive numbers")
    return values


def main():
    src = os.path.abspath(sys.argv[1])
    for tool in ("meson", "ninja", "cc", "pkg-config"):
        if not shutil.which(tool):
            print(f"SKIP: {tool} is not installed")
            return SKIP
    with open(os.path.join(src, "README.md"), encoding="utf-8") as f:
        blocks = blocks_of_c_section(f.read())
    program = one_block(blocks, "c", "int main(void)")
    install = one_block(blocks, "sh", "meson install")
    with_rpath = one_block(blocks, "sh", "-rpath")
    with_ld_path = one_block(blocks, "sh", "LD_LIBRARY_PATH=")
    if "--prefix=\"$prefix\"" not in install:
        raise SystemExit("FAIL: the README's install block no longer installs into $prefix")
    # The LD_LIBRARY_PATH block follows the run path's, whose PKG_CONFIG_PATH it keeps.
    exports = [line for line in with_rpath.splitlines() if line.startswith("export PKG_CONFIG_PATH=")]
    if len(exports) != 1:
        raise SystemExit("FAIL: the README's run path block sets PKG_CONFIG_PATH not once")
    export = exports[0]

    # Nothing of the caller's search paths (meson test sets LD_LIBRARY_PATH to the
    # build tree, which would hide a missing run path).
    env = {k: v for k, v in os.environ.items()
           if k not in ("LD_LIBRARY_PATH", "PKG_CONFIG_PATH", "PKG_CONFIG_SYSROOT_DIR",
                        "PKG_CONFIG_LIBDIR", "LIBRARY_PATH", "CPATH", "C_INCLUDE_PATH")}
    with tempfile.TemporaryDirectory() as tmp:
        prefix = os.path.join(tmp, "opt", "marschner")
        build = os.path.join(tmp, "build-opt")
        must(run(["meson", "setup", build, src, f"--prefix={prefix}", "-Dtests=false",
                  "-Dtools=disabled", "-Dpython=disabled", "-Dsimd=disabled"], tmp, env),
             "meson setup --prefix")
        must(run(["ninja", "-C", build], tmp, env), "ninja")
        must(run(["meson", "install", "-C", build, "--quiet"], tmp, env), "meson install")
        if not os.path.exists(os.path.join(prefix, "lib/x86_64-linux-gnu/pkgconfig/marschner.pc")):
            found = [os.path.relpath(os.path.join(d, f), prefix)
                     for d, _, files in os.walk(prefix) for f in files if f == "marschner.pc"]
            print(f"SKIP: this machine's meson installs the .pc as {found}; the README's "
                  "command names Debian x86-64's lib/x86_64-linux-gnu/pkgconfig")
            return SKIP

        work = os.path.join(tmp, "work")
        os.mkdir(work)
        with open(os.path.join(work, "prog.c"), "w", encoding="utf-8") as f:
            f.write(program)
        env["prefix"] = prefix

        # The failures the README describes.
        system_wide = run(["pkg-config", "--exists", "marschner"], work, env).returncode == 0
        if not system_wide:
            p = run("pkg-config --cflags --libs marschner", work, env, shell=True)
            if p.returncode == 0 or "was not found" not in p.stderr:
                raise SystemExit(f"FAIL: without PKG_CONFIG_PATH pkg-config should not find "
                                 f"marschner: exit {p.returncode}, {p.stderr!r}")
        build_only = with_ld_path.strip().splitlines()[0]
        must(run(f"{export}\n{build_only}",
                 work, env, shell=True), "the build without the run path")
        p = run(["./prog"], work, env)
        if p.returncode == 0 or "libmarschner.so.1: cannot open shared object file" not in p.stderr:
            raise SystemExit(f"FAIL: without the run path or LD_LIBRARY_PATH the program "
                             f"should not start: exit {p.returncode}, {p.stderr!r}")
        print("without the run path:", p.stderr.strip())

        # The README's commands, as written.
        os.unlink(os.path.join(work, "prog"))
        p = must(run(with_rpath, work, env, shell=True), "the README's build with the run path")
        s_rpath = printed_s(p.stdout, "the program built with the run path")
        loaded = run(["ldd", "./prog"], work, env).stdout
        lib_line = [line for line in loaded.splitlines() if "libmarschner" in line]
        if not lib_line or prefix not in lib_line[0]:
            raise SystemExit(f"FAIL: the program loads {lib_line}, not the library in {prefix}")
        print("with the run path:", p.stdout.strip(), "|", lib_line[0].strip())

        os.unlink(os.path.join(work, "prog"))
        p = must(run(f"{export}\n{with_ld_path}", work, env, shell=True),
                 "the README's build and run with LD_LIBRARY_PATH")
        s_ld = printed_s(p.stdout, "the program run with LD_LIBRARY_PATH")
        if s_ld != s_rpath:
            raise SystemExit(f"FAIL: the two runs printed {s_rpath} and {s_ld}")
        print("with LD_LIBRARY_PATH:", p.stdout.strip())
    print("OK: the README's commands build and run a consumer of the installed library")
    return 0


if __name__ == "__main__":
    sys.exit(main())
