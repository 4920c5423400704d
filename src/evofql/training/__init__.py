"""Training runs: attempts of the FQL controller in a scenario, checkpointed and resumable."""
