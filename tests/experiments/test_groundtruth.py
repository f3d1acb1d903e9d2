"""The ground truth of the behaviours (experiments/scenarios/groundtruth.py): the causes of Table 1
where the robot is, read from the world files, and the episodes judged against them.

The causes are functions of the simulator's ground truth (the base pose and the feet), so most
tests hand them poses; one real scenario run checks the verdict's ground-truth key."""

import math

import numpy as np
import pytest

from cpgflow.experiments.closed_loop.paths import FEET, POSE
from cpgflow.experiments.scenarios import groundtruth as gt
from cpgflow.experiments.scenarios import run_scenario, verdict
from cpgflow.experiments.scenarios.behaviour import LABEL
from cpgflow.robots.channels import SensorParams
from cpgflow.robots.model import HexapodParams
from cpgflow.robots.worlds import load_world
from cpgflow.runtime import Recording

DT = 1 / 27
#: the feet of the neutral stance around the base, m (x ahead, y left)
STANCE = np.array([[0.2, -0.15], [0.0, -0.17], [-0.15, -0.15], [0.2, 0.15], [0.0, 0.17], [-0.15, 0.15]])


def poses(x, y=0.0, yaw=0.0, z=0.12, feet_z=0.0, feet=None) -> Recording:
    """A recording of the base at ``x`` (an array: one tick each), the feet in stance around it."""
    x = np.atleast_1d(np.asarray(x, float))
    n = len(x)
    pose = np.stack([x, np.full(n, y), np.full(n, z), np.full(n, yaw)], axis=1)
    if feet is None:
        c, s = math.cos(yaw), math.sin(yaw)
        fx = x[:, None] + c * STANCE[:, 0] - s * STANCE[:, 1]
        fy = y + s * STANCE[:, 0] + c * STANCE[:, 1]
        feet = np.stack([fx, np.broadcast_to(fy, fx.shape), np.full(fx.shape, feet_z)], axis=2)
    return Recording(np.arange(n), {POSE: pose[:, None], FEET: feet[:, None]}, dt=DT)


def at(world, x, **kw) -> dict[str, bool]:
    """The causes present exactly at base position ``x``: their names."""
    return {k for k, v in gt.exact_causes(poses([x], **kw), world).items() if v[0]}


def test_the_tolerance_is_the_body_length_of_the_robot_model():
    assert gt.BODY_LENGTH == HexapodParams().length
    assert set(gt.CAUSE_OF) == set(LABEL.values()) - {LABEL["other"]}


@pytest.mark.parametrize(
    "x, expected",
    [
        (0.5, {"level_floor"}),  # x -1.0 .. 1.5: level floor (the barriers out of the IR rays' reach)
        (1.8, {"default"}),  # 1.5 .. 2.1: the 4° incline, neither level floor nor a slope
        (2.6, {"up_slope"}),  # 2.2 .. 3.0: 10° up
        (4.4, {"down_slope"}),  # 3.9 .. 4.9: 10° down
        (6.6, {"level_floor", "light", "strong_light"}),  # 4.9 .. 7.4, the lamp at x 7.0
        (5.0, {"level_floor", "light"}),  # the lamp 1.8 m ahead of the LDRs
        (8.0, {"level_floor", "light"}),  # beyond the terrain: the plain floor, past the lamp
    ],
)
def test_the_parcours_ground_at_known_x(x, expected):
    assert at(load_world("parcours"), x) == expected


def test_the_parcours_rough_segment_and_its_holes():
    world = load_world("parcours")
    assert "rough" in at(world, 3.45)  # 3.0 .. 3.9
    # a foot over one of the segment's holes: rough ground and losing ground contact
    from cpgflow.robots.worlds import heightmap

    h, xs, ys = heightmap(world.terrain)
    i, j = np.unravel_index(np.argmin(h[:, (xs > 3.0) & (xs < 3.9)]), h[:, (xs > 3.0) & (xs < 3.9)].shape)
    hole = xs[(xs > 3.0) & (xs < 3.9)][j], ys[i]
    feet = np.tile([[*hole, 0.1]], (1, 6, 1))
    assert {"rough", "losing_contact"} <= at(world, 3.45, feet=feet)
    assert "losing_contact" not in at(world, 3.45, feet=np.tile([[3.45, 0.8, 0.1]], (1, 6, 1)))


def test_a_downhill_slope_walked_up_is_an_upward_slope():
    world = load_world("parcours")
    assert "up_slope" in at(world, 4.4, yaw=math.pi)
    assert "down_slope" in at(world, 2.6, yaw=math.pi)


def test_the_tolerance_reaches_a_body_length_along_the_path():
    world = load_world("parcours")
    x = np.arange(0.0, 3.0, 0.002)  # walking up to the crest of the upward slope (2.2 .. 3.0)
    exact, near = gt.exact_causes(poses(x), world), gt.causes(poses(x), world)
    first = x[np.argmax(exact["up_slope"])]
    assert first == pytest.approx(2.2, abs=0.01)
    assert x[np.argmax(near["up_slope"])] == pytest.approx(first - gt.BODY_LENGTH, abs=0.03)
    assert not near["up_slope"][x < first - gt.BODY_LENGTH - 0.03].any()


def test_the_trap_pit_under_the_caught_foot_is_losing_contact():
    world = load_world("trap")
    hole = world.terrain.holes[0].position
    feet = np.tile([[hole[0], 0.5, 0.0]], (1, 6, 1))
    assert "losing_contact" not in at(world, 0.0, feet=feet)
    feet[0, 0, :2] = hole  # R1 in the pit
    assert {"losing_contact", "rough", "level_floor"} <= at(world, 0.0, feet=feet)


def test_turned_over_is_upside_down():
    world = load_world("flat")
    assert at(world, 0.0, feet_z=0.3) >= {"upside_down"}
    assert "upside_down" not in at(world, 0.0)


def test_light_distances_come_from_the_ldr_model_and_the_detectors():
    th, near = gt.thresholds(), SensorParams().ldr_near
    for candela in (100.0, 1000.0):  # the "normal" and "strong" lamps
        for lux in (th.light_lx, th.strong_lx):
            d = gt.light_distance(candela, lux)
            assert candela / (d**2 + near**2) == pytest.approx(lux)  # robots/sensors.py, on axis
    # a normal lamp: the light from 1.8 m, the strong light from 0.5 m (preprocessing.yaml: 30 lx,
    # 400 lx on the 500 lx full scale of the sensor interface)
    assert gt.light_distance(100.0, th.light_lx) == pytest.approx(1.83, abs=0.01)
    assert gt.light_distance(100.0, th.strong_lx) == pytest.approx(0.50, abs=0.01)
    assert gt.light_distance(100.0, th.light_lx, ambient=th.light_lx) == math.inf


def test_the_lamp_of_the_parcours_is_light_within_the_computed_distance():
    world = load_world("parcours")
    lamp = np.array(world.lights[0].position)
    reach = gt.light_distance(world.lights[0].candela, gt.thresholds().light_lx)
    ldr = gt._mount_xy(SensorParams().ldr_mounts["LDR1"])[0]  # LDR ahead of the base
    z = 0.12 + SensorParams().ldr_mounts["LDR1"].xyz[2]
    ahead = math.sqrt(reach**2 - (lamp[2] - z) ** 2 - 0.03**2)  # the LDR 3 cm off the axis
    assert "light" in at(world, lamp[0] - ldr - ahead + 0.02)
    assert "light" not in at(world, lamp[0] - ldr - ahead - 0.05)


def _steers(distance_m: float, ticks: int = 100) -> bool:
    """Whether the orienting graph (graphs/orienting.yaml) steers away with its front left IR held
    at ``distance_m`` from an obstacle, through the closed loop's sensor interface scaling."""
    from cpgflow.experiments.closed_loop.graph import closed_loop_graph
    from cpgflow.experiments.scenarios.behaviour import STEERING_U
    from cpgflow.runtime import Graph
    from cpgflow.runtime.plugins import graph_dirs

    interface = closed_loop_graph().validate().blocks["sensors.ir1"].block  # its SensorScale
    proximity = float(interface.output(distance_m))
    orienting = Graph.load(graph_dirs()[0] / "orienting.yaml").build(probes=["orient.u_L", "orient.u_R"])
    quiet = {k: np.zeros(ticks) for k in ("IR2", "IR3", "IR4", "LDR1", "LDR2")}
    out = orienting.run(ticks, inputs={"IR1": np.full(ticks, proximity), **quiet})
    return bool(max(out["orient.u_L"][-1], out["orient.u_R"][-1]) > STEERING_U)


def test_an_obstacle_is_a_cause_from_where_the_orienting_unit_turns_away_from_it():
    """The obstacle cause reaches as far as a front IR reading that turns the orienting unit's IR
    controller on (0.39 m with the [G] weights), not the 0.5 m from which the sensor reads anything:
    like the light's, it is where the controller responds."""
    on = gt.thresholds().ir_on_m
    assert _steers(on - 0.005) and not _steers(on + 0.005)
    assert 0.3 < on < 0.5  # within the sensor interface's range, short of its end
    # a box ahead (scenario_obstacles: its face at x 0.64), seen along IR1's ray (10° to the left)
    world = load_world("scenario_obstacles")
    box = world.obstacles[0]
    face = box.position[0] - box.size[0] / 2
    ir1 = SensorParams().ir_mounts["IR1"]
    ahead = gt._mount_xy(ir1)[0]
    along = math.cos(math.radians(ir1.yaw_deg))
    assert "obstacles" in at(world, face - ahead - (on - 0.01) * along)
    assert "obstacles" not in at(world, face - ahead - (on + 0.01) * along)


def test_a_predator_is_present_for_its_duration():
    world = load_world("scenario_predator")
    p = world.predators[0]
    t = np.arange(int(40 / DT)) * DT
    present = gt.exact_causes(poses(np.zeros(len(t))), world)["predator"]
    assert np.array_equal(present, (t >= p.time - 1e-9) & (t < p.time + p.duration - 1e-9))


def test_a_false_episode_costs_precision_and_a_missed_stretch_recall():
    n = int(60 / DT)
    escape, walk = LABEL["predator"], LABEL["level_floor"]
    labels = np.full(n, walk, dtype=object)
    labels[int(10 / DT) : int(20 / DT)] = escape  # after the attack at 10 s: correct
    labels[int(40 / DT) : int(45 / DT)] = escape  # no predator: false
    labels[int(50 / DT) : int(51 / DT)] = escape  # shorter than an episode: not counted
    t = np.arange(n) * DT
    present = {c: np.zeros(n, bool) for c in gt.CAUSES}
    present["level_floor"][:] = True
    present["predator"] = ((t >= 10) & (t < 12)) | ((t >= 30) & (t < 32))  # two attacks, one missed
    x = np.linspace(0, 1, n)
    eps, scores = gt.compare(labels, present, DT, gt.MIN_EPISODE_S, x)
    s = scores[escape]
    assert (s.episodes, s.correct, s.precision) == (2, 1, 0.5)
    assert (s.stretches, s.found, s.recall) == (2, 1, 0.5)
    assert [(round(e.start_s), round(e.x_m, 2)) for e in s.false] == [(40, round(x[int(40 / DT)], 2))]
    assert scores[walk].precision == 1.0 and scores[walk].recall == 1.0
    row = next(r for r in gt.table(scores) if r["behaviour"] == escape)
    assert row["false_episodes"][0]["start_s"] == pytest.approx(40, abs=0.1)
    # Table 1 ranks the predator above level floor: the attacks are due, the walk around them
    # (one stretch: the attacks' 2 s gaps are shorter than an episode)
    _, scores = gt.compare(labels, present, DT, gt.MIN_EPISODE_S, x, gt.expected(present))
    assert (scores[escape].due, scores[escape].due_found) == (2, 1)
    assert (scores[walk].due, scores[walk].due_found) == (1, 1)


def test_the_predator_scenario_verdict_has_its_escape_right():
    run = run_scenario("predator_aw", seed=0)
    v = verdict(run)
    escape = v["groundtruth"][LABEL["predator"]]
    assert escape["episodes"] >= 1 and escape["precision"] == 1.0 and escape["recall"] == 1.0
    assert v["groundtruth"][LABEL["level_floor"]]["false_episodes"] == []


def test_parcours_writes_the_table_over_its_seeds(tmp_path):
    from cpgflow.runtime.cli import main

    assert (
        main(["experiment", "parcours", "--seconds", "14", "--seeds", "0,1", "--out", str(tmp_path), "-q"])
        == 0
    )
    rows = (tmp_path / "groundtruth.csv").read_text().splitlines()
    escape = next(r for r in rows if r.startswith(LABEL["predator"]))
    assert escape.split(",")[2:5] == ["2", "2", "1.0"]  # one escape per seed, after the attack at 10 s
    assert (tmp_path / "seed1" / "parcours.json").is_file()
    assert (
        "| tripod escape (predator) | predator | 2 | 2 | 1.00 |" in (tmp_path / "groundtruth.md").read_text()
    )

    import json

    from cpgflow.experiments.results import parcours_section

    result = json.loads((tmp_path / "seed0" / "parcours.json").read_text())
    section = parcours_section([result], result["groundtruth"], 14.0)
    assert "| tripod escape (predator) | predator | 1 | 1 | 1.00 |" in section
    # the targets close the pooled table: 14 s show two behaviours, none outside its cause
    md = (tmp_path / "groundtruth.md").read_text()
    assert "| seed 0: 2, seed 1: 2 | ✗ not met |" in md and "| 0 false | ✓ met |" in md
