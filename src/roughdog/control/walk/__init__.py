"""The static walk (paper sections 3.3 and 4): plans steps two at a time and executes them
with stability recovery, body stabilisation and closed-loop foot placement."""
