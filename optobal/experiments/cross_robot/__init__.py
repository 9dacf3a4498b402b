"""The cross-robot comparison: one pendulum protocol scaled to every robot, vision against
blind balancing (docs/results_cross_robot.md, `scripts/reproduce_cross_robot.py`)."""
