"""Scenarios, the runner, outcome detection, metrics and results."""
