"""Generated layouts: families of closed worlds drawn from a seed, as ordinary scenarios.

A layout is named by its family and seed (:func:`layout_name`, e.g. ``corridor-2000017``);
:func:`generate_layout` makes it, the same pair always the same scenario, and
``evofql generate`` writes it as a scenario file. The seeds are split into disjoint ranges
(:data:`SPLITS`): training draws from ``train`` (:func:`draw_layout`), choosing looks at
``validation``, and the fixed benchmark suite of ``test`` (:func:`suite_layouts`) is the one
reader of the test seeds. docs/layouts.md describes the families and the rules.

- :mod:`~evofql.world.layouts.generation`: layouts made from a family and a seed: drawn, held
  to the generator's rules, measured and named;
- :mod:`~evofql.world.layouts.splits`: the splits of layout seeds;
- :mod:`~evofql.world.layouts.corridor`: one closed corridor with turns left and right, square
  or rounded, and dead-end side branches;
- :mod:`~evofql.world.layouts.rooms`: two to four rooms joined by doors off the straight way;
- :mod:`~evofql.world.layouts.pillars`: a hall of pillars and short walls;
- :mod:`~evofql.world.layouts.maze`: an open grid maze with loops, dead ends and traps;
- :mod:`~evofql.world.layouts.geometry`: what the families share: the plan of a draw, its
  walls, the frame of a hall, gaps between footprints.
"""

from evofql.world.layouts.generation import (
    FAMILIES,
    draw_layout,
    generate_layout,
    layout_name,
    layout_yaml,
    suite_layouts,
)
from evofql.world.layouts.splits import SPLITS, split_of

__all__ = ["FAMILIES", "SPLITS", "draw_layout", "generate_layout", "layout_name",
           "layout_yaml", "split_of", "suite_layouts"]
