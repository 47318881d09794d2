"""The cffi builder of the extension marschner._native (out-of-line API mode), and,
run as a script, the writer of its C source for the meson build of the wheel:

    python3 emit.py declarations.h _native.c
"""

import sys

import cffi

MODULE = "marschner._native"
SOURCE = "#include <marschner/marschner.h>"


def new_builder(declarations, **compile_options):
    """A cffi.FFI with the declarations of `declarations` (a path) and the source
    that includes the library's header; compile_options go to set_source."""
    builder = cffi.FFI()
    with open(declarations, encoding="utf-8") as f:
        builder.cdef(f.read())
    builder.set_source(MODULE, SOURCE, **compile_options)
    return builder


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: emit.py DECLARATIONS_H OUTPUT_C")
    new_builder(argv[1]).emit_c_code(argv[2])


if __name__ == "__main__":
    main(sys.argv)
