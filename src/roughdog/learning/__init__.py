"""Learning: hierarchical apprenticeship learning of costs, policy search for maneuvers."""
