"""One analysis: routes or network movements in, sweeps, checks and fillets out, as
typed results."""
