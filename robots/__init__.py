"""cpgflow.robots: the simulated AMOS-WD06 hexapod (pybullet) and its worlds.

- ``hexapod``: the parameterised model, its URDF, joint order and windows, the physics client;
- ``sensors``: the 20 sensor channels of the paper (FC1..FC6, LDR1-2, IR1..IR7, GR, IM, I, UD, AW);
- ``worlds``: worlds declared in ``worlds/*.yaml`` (flat, slopes, rough with holes, obstacles,
  light, predator, the Fig. 3B parcours);
- ``block``: the robot as a graph block (``cpgflow.robots.block:AMOSWD06``).

Nothing is imported here, so ``import cpgflow.robots`` does not load pybullet.
"""
