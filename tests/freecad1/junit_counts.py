"""Add up pytest JUnit XML files: prints ``N passed, N failed, N skipped`` (errors count as failed)."""
import sys
import xml.etree.ElementTree as ET


def counts(paths):
    tests = failed = skipped = 0
    for path in paths:
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError):
            continue  # a phase that did not run writes no file; its failure is reported by run.sh
        suites = [root] if root.tag == "testsuite" else list(root.iter("testsuite"))
        for s in suites:
            tests += int(s.get("tests", 0))
            failed += int(s.get("failures", 0)) + int(s.get("errors", 0))
            skipped += int(s.get("skipped", 0))
    return tests - failed - skipped, failed, skipped


if __name__ == "__main__":
    p, f, s = counts(sys.argv[1:])
    print(f"{p} passed, {f} failed, {s} skipped")
