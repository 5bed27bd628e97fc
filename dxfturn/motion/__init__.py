"""The aircraft in motion: the exact steering law and its one sampler, the sweep of an
aircraft along a guideline with its curve table, and the movements through a taxiway
network."""
