# Self-untrapping (the paper's Fig. 3D, E): the right front foot R1 starts in a hole without
# ground contact, in each of three hole shapes (a square pit, a slot across the walking
# direction, a trench along it: robots/worlds/trap*.yaml). The shipped controller (chaos on
# losing ground contact) against every forced periodic gait (p = 4, 5, 6, 8, 9) and the shipped
# controller that switches to the fast wave instead of chaos (lc8). Each seed sets the sensor
# noise and a small start offset, the same for every controller: a paired comparison.
#
#   cpgflow sweep examples/sweeps/untrapping.yaml --out runs/sweep
#
# 1050 trials of 45 simulated seconds: about 40 minutes on 2 cores (`--scheduler` for a cluster).
# `cpgflow experiment untrapping --out DIR` runs the same trials and writes the per-shape table.
name: untrapping
run: untrapping
params: {seconds: 45}
axes:                                  # seed by seed, every shape and controller: a sweep
  seed: {range: [1, 50]}               # stopped early still holds paired trials
  world: [trap, trap_slot, trap_trench]
  condition: [chaos, "4", "5", "6", "8", "9", lc8]
metrics: [escaped, t_escape_s, t_leg_freed_s, chaos_s, fell, max_distance_m]
report:                                # escape rates with 95 % intervals; McNemar against chaos
                                       # over the trials of the same shape and seed (pooled over
                                       # the shapes; `experiment untrapping` also per shape)
  rate: escaped
  by: [condition]
  pair: [world, seed]
  baseline: chaos
  title: "Self-untrapping: escaped within 45 s, 3 hole shapes x 50 paired seeds"
