"""MuJoCo world: scenes, stepping, state readers, the off-screen camera, disturbances."""
