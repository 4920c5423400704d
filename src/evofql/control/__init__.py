"""The controller: fuzzy Q-learning over the fuzzified flow densities (Sections II.C, III.A).

:mod:`evofql.control.fql` holds the learning core of eqs. (2), (4)–(6) as pure functions over
a q table of shape ``(num_rules, num_actions)`` (Table I: 8 rules × 4 actions), and the small
stateful :class:`~evofql.control.fql.FQLController` a training loop drives.
"""
