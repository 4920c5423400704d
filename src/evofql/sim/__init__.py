"""Simulator backends behind one interface (:class:`evofql.sim.backend.Backend`)."""
