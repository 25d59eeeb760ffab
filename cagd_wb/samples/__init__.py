"""Geometry used by demos, checks and tests: never by product code paths (see docs/architecture.md)."""
