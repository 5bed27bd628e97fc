"""Regression checks of drawings: what a designer signed off on, and what moved since."""
