"""cpgflow.robots: the simulated AMOS-WD06 hexapod (pybullet) and its worlds.

Dependencies point one way, from the numbers to the simulation (pybullet-free modules marked *):

- ``model`` *: joint names and order, joint windows, every parameter of the model and its
  physics rates (the values the project runs, with their measured reasons);
- ``urdf`` *: the URDF text generated from the parameters;
- ``channels`` *: the 20 sensor channels of the paper (FC1..FC6, LDR1-2, IR1..IR7, GR, IM, I, UD,
  AW) and the parameters of their models;
- ``worlds`` *: worlds declared in ``worlds/*.yaml`` (flat, slopes, rough with holes, obstacles,
  light, predator, the Fig. 3B parcours), loaded and validated;
- ``env``: a world built into a pybullet client, with its scripted events;
- ``sensors``: reading the channels in a world;
- ``hexapod``: one robot in its world: control ticks, the scripting API (place, turn over, push,
  obstacle contact, observers), saving and restoring its whole state;
- ``block`` *: the robot as a graph block (``cpgflow.robots.block:AMOSWD06``), its worlds the
  simulator's resource (pybullet is imported when a simulator is built);
- ``actuators`` *: the controller's motor commands onto the robot's joint targets;
- ``camera`` *: where a picture of the robot is taken from (the following camera);
- ``render``: pictures of the robot, headless, in a pybullet client of their own: a pose per tick
  recorded while a run goes (``PoseLog``), drawn afterwards by the EGL renderer or the
  TinyRenderer (``Renderer``), for the videos of ``cpgflow run --video`` and ``cpgflow render``.

Nothing is imported here, so ``import cpgflow.robots`` does not load pybullet.
"""
