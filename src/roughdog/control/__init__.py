"""Controllers: joint set-points from state estimates (no simulator imports)."""
