"""Presenting typed results: what is drawn (features, annotation), the JSON report and
the terminal summary. Plain data in, plain data or text out; no DXF, no files."""
