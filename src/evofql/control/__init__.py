"""The controller: fuzzy Q-learning over the fuzzified flow densities (Sections II.C, III.A)
and the evolutionary correction of its Q-tables (Section III.B), pure over arrays.

- :mod:`~evofql.control.evolution`: The evolutionary correction of the Q-tables (Section III.B,
  eq. (7));
- :mod:`~evofql.control.fuzzy_q`: Fuzzy Q-learning (Section II.C, Section III.A, Table I, eqs.
  (2), (4)–(6)).
"""
