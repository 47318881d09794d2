#!/usr/bin/env python3
"""Adds up the results of the test runs that scripts/run-tests.sh and .ci/run make
and prints one line per run and a closing line with the totals,
"N passed, N failed, N skipped"; exits 1 if any test failed or a run left no
results. Each argument is LABEL=PATH, PATH one of:
  - a meson test log (BUILD/meson-logs/*.json): OK and EXPECTEDFAIL pass, SKIP is
    skipped, anything else (FAIL, TIMEOUT, ERROR, UNEXPECTEDPASS) fails;
  - a JUnit XML file (pytest --junitxml): its tests, failures, errors, skipped;
  - a text file of "PASS name" / "FAIL name" / "SKIP name" lines (the fuzzers);
  - "exit:N": a step that ran no countable test, passed if N is 0.
A missing or unreadable PATH counts as one failure, so a run that died before
it wrote its results cannot pass unseen."""
import json
import sys
import xml.etree.ElementTree as ET


def count_meson(path):
    passed = failed = skipped = 0
    with open(path, encoding="utf-8") as f:
        for line in f:
            if not line.strip():
                continue
            result = json.loads(line)["result"]
            if result in ("OK", "EXPECTEDFAIL"):
                passed += 1
            elif result == "SKIP":
                skipped += 1
            else:
                failed += 1
    return passed, failed, skipped


def count_junit(path):
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    passed = failed = skipped = 0
    for s in suites:
        tests, skip = int(s.get("tests", 0)), int(s.get("skipped", 0))
        bad = int(s.get("failures", 0)) + int(s.get("errors", 0))
        passed += tests - skip - bad
        failed += bad
        skipped += skip
    return passed, failed, skipped


def count_lines(path):
    counts = {"PASS": 0, "FAIL": 0, "SKIP": 0}
    with open(path, encoding="utf-8") as f:
        for line in f:
            word = line.split(" ", 1)[0].strip()
            if word in counts:
                counts[word] += 1
    return counts["PASS"], counts["FAIL"], counts["SKIP"]


def count(path):
    if path.startswith("exit:"):
        return (1, 0, 0) if path == "exit:0" else (0, 1, 0)
    if path.endswith(".json"):
        return count_meson(path)
    if path.endswith(".xml"):
        return count_junit(path)
    return count_lines(path)


def main(args):
    total = [0, 0, 0]
    for arg in args:
        label, _, path = arg.partition("=")
        try:
            p, f, s = count(path)
            note = ""
        except (OSError, ValueError, KeyError, ET.ParseError) as e:
            p, f, s = 0, 1, 0
            note = f" (no results: {e})"
        print(f"{label}: {p} passed, {f} failed, {s} skipped{note}")
        total = [total[0] + p, total[1] + f, total[2] + s]
    print(f"{total[0]} passed, {total[1]} failed, {total[2]} skipped")
    return 1 if total[1] else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
