"""Physical constants with one home."""

#: Gravitational acceleration [m/s^2]: MuJoCo's default ``<option gravity>``, which every
#: scene in scenes/ keeps (tests/world/test_scene_battery.py checks each compiled model).
GRAVITY_M_S2 = 9.81
