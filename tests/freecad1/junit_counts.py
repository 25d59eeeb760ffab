"""Add up pytest JUnit XML files: prints ``N passed, N failed, N skipped`` (errors count as failed;
``--crashed N`` adds N failed for runs that died before writing their file, e.g. on a segfault)."""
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
    args = sys.argv[1:]
    crashed = 0
    if args[:1] == ["--crashed"]:
        crashed, args = int(args[1]), args[2:]
    p, f, s = counts(args)
    f += crashed
    print(f"{p} passed, {f} failed, {s} skipped")
