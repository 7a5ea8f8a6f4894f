"""Planning: route, footsteps, cubic splines and motion QPs."""
