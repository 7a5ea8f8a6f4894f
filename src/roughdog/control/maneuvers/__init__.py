"""Specialised maneuvers (paper sec. 3.5), each a behaviour of its own file: the front-leg
jump, the back-leg climb, the gap cross and the barrier cross. Each starts from a four-foot
stance in front of its obstacle (`planning.obstacles`), takes the robot over it and ends on
four feet, where the walk takes over again."""
