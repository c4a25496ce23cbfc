"""Tests of handover.kernels against the float64 references in tests/reference."""
