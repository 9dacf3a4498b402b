"""Paper 001: reactive biped walking with an event-based FSM, the capture point and a
three-priority operational-space whole-body controller (DYROS-RED-like biped)."""
