"""Figures (matplotlib, PNG) and Rerun recordings."""
