#!/usr/bin/env bash
# Placeholder until the FreeCAD 1.0 runner lands (issue: runs on FreeCAD 1.0 too).
echo "FreeCAD 1.0 suite: not built yet" >&2
exit 0
