"""The names of the presets of a training run, in a module that imports nothing, so that the
command line can offer them without loading the training code (the perception).

The presets themselves are built by :func:`evofql.learners.fql.presets.preset_config`.
"""

PRESETS = ("paper", "tuned", "evofql")
"""``paper``: Table II as written; ``tuned``: R1's d_max capped and its progress term × 500;
``evofql``: our navigator (docs/navigator.md)."""
DEFAULT_PRESET = "tuned"
"""The preset of a run that names none."""
