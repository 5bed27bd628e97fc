"""Fillets: the handbook formulae, a curve's plan geometry, the proofs on the run's
motions, the proposals, the design of each curve and route, and the calculator."""
