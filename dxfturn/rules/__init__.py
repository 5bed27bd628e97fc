"""What is required: the aircraft data and its checks, the ICAO and FAA tables and the
rules that look them up, and the criteria (the one tolerance, when a requirement is
met, the verdict)."""
