"""Simulator backends behind one interface (:class:`evofql.sim.backend.Backend`).

- :mod:`~evofql.sim.backend`: The one interface every simulator backend implements (MuJoCo,
  CoppeliaSim);
- :mod:`~evofql.sim.coppeliasim`: The CoppeliaSim backend: the paper's simulator, driven through
  its ZMQ remote API;
- :mod:`~evofql.sim.factory`: Choosing a backend by name, and the command-line flags that do it;
- :mod:`~evofql.sim.gl`: Headless OpenGL for MuJoCo's renderer: EGL by default, OSMesa as the
  fallback;
- :mod:`~evofql.sim.mjcf`: The MuJoCo model of a scenario: floor, textured walls, the target
  disc and the P3-DX;
- :mod:`~evofql.sim.mujoco_backend`: The embedded simulator: the P3-DX in MuJoCo, headless (the
  default backend).
"""
