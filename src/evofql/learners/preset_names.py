"""The names of the presets of a training run, in a module that imports nothing, so that the
command line can offer them without loading the training code (the perception).

The presets themselves are built by :func:`evofql.learners.fql.presets.preset_config`.
"""

PRESETS = ("paper", "tuned", "evofql", "paper-classic")
"""``paper``: Table II as written; ``tuned``: R1's d_max capped and its progress term × 500;
``evofql``: our navigator (docs/navigator.md); ``paper-classic``: ``paper`` with the paper's
own perception too, single-scale Horn–Schunck on the full frame (Section III-A)."""
REPRODUCED_PRESETS = PRESETS[:3]
"""The presets ``evofql reproduce`` runs unless told (``--presets paper-classic`` adds the
paper's own flow through every table; its classic flow costs several times the default's)."""
DEFAULT_PRESET = "tuned"
"""The preset of a run that names none."""
