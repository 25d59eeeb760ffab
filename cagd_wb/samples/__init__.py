"""Geometry used by demos, checks and tests, one module a capability: never by product code paths (see
docs/architecture.md). Every function named ``demo_*(doc)`` here is a demo entry (``python -m cagd_wb demo``
runs them in order); the other functions build the sketches, edges and point sets that the demos, the
commands' ``prepare_test`` hooks and the tests share."""
