"""Regression checks of drawings: what a designer signed off on, and what moved since.

``expected`` (the file's content and format), ``structure`` (what a file must hold),
``recorded`` (its options), ``store`` (saving, loading), ``moved`` (comparing) and
``cases`` (the regression suite's cases file); ``expect`` names them all at one path.
"""
