"""What the coefficient scripts (i0e-coefficients.py, normal-coefficients.py) share:
their command line. Without arguments a script prints its header; `--check FILE`
exits 0 where FILE is that text and 1 where it differs (tests/vectors/meson.build
checks the committed headers so)."""
import sys


def check_or_print(text):
    """Exits after --check FILE; otherwise prints text and returns."""
    if len(sys.argv) == 3 and sys.argv[1] == "--check":
        with open(sys.argv[2]) as f:
            same = f.read() == text
        print("%s: %s" % (sys.argv[2], "this script's output" if same
                          else "differs from this script's output"))
        sys.exit(0 if same else 1)
    sys.stdout.write(text)
