"""Performance benchmarks (measured figures, returned as data; never asserted in tests)."""
