"""Studies: the computations behind committed results, each a module with ``run(...) -> data`` (no files)."""
