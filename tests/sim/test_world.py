"""The simulated terrain is the height map: ray casts, resting feet, vertical faces."""

import mujoco
import numpy as np
import pytest

from roughdog.conventions import GRAVITY_M_S2
from roughdog.robot.params import LITTLEDOG
from roughdog.sim.physics import Physics
from roughdog.sim.world import build_model, scene_xml
from roughdog.terrain import HeightMap, make_course


def _ray_down(model, data, x, y, z_top=1.0):
    geomid = np.zeros(1, dtype=np.int32)
    terrain_only = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)  # geom group 0
    dist = mujoco.mj_ray(
        model,
        data,
        np.array([x, y, z_top]),
        np.array([0.0, 0.0, -1.0]),
        terrain_only,
        1,
        -1,
        geomid,
    )
    return z_top - dist


@pytest.mark.parametrize("cls", ["rocks", "steps", "logs", "side_slope"])
def test_ray_casts_match_the_map(cls):
    course = make_course(cls, height_m=0.08, seed=3)
    model = build_model(course)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    rng = np.random.default_rng(0)
    x0, x1, y0, y1 = course.extent_m
    # At cell centres (heightfield vertices) the surfaces agree exactly.
    i = rng.integers(0, course.nx, 200)
    j = rng.integers(0, course.ny, 200)
    for ii, jj in zip(i, j):
        z = _ray_down(model, data, course.x_m[ii], course.y_m[jj])
        assert z == pytest.approx(course.heights[jj, ii], abs=2e-5)
    # Between centres MuJoCo triangulates the cell and the map is bilinear: they differ by at
    # most a quarter of the cell's twist h00 + h11 - h01 - h10.
    xs = rng.uniform(x0, x1, 300)
    ys = rng.uniform(y0, y1, 300)
    H = course.heights
    for x, y in zip(xs, ys):
        ii = min(int((x - course.origin[0]) / course.resolution), course.nx - 2)
        jj = min(int((y - course.origin[1]) / course.resolution), course.ny - 2)
        twist = abs(H[jj, ii] + H[jj + 1, ii + 1] - H[jj, ii + 1] - H[jj + 1, ii])
        z = _ray_down(model, data, x, y)
        assert abs(z - course.height(x, y)) <= 0.25 * twist + 2e-5


def _probe_model(
    course: HeightMap, geom: str, pos, vel_x: float = 0.0, *, joints: str = "<freejoint/>"
):
    """The course's terrain with one free body: the foot sphere, a shin capsule or a box."""
    xml = scene_xml(course).replace(
        "</worldbody>",
        f"""
    <body name="probe" pos="{pos[0]} {pos[1]} {pos[2]}">{joints}{geom}</body>
    </worldbody>""",
    )
    model = mujoco.MjModel.from_xml_string(xml)
    ref = build_model(course)
    model.hfield_data[:] = ref.hfield_data
    data = mujoco.MjData(model)
    adr = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "root")]
    data.qpos[adr : adr + 3] = (0, 0, 5.0)  # the robot out of the way, falling from high up
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "probe")
    dof = model.body_dofadr[body]
    data.qvel[dof] = vel_x
    return model, data, body


FOOT = (
    f'<geom type="sphere" size="{LITTLEDOG.foot_radius_m}" mass="0.1" contype="2" '
    f'conaffinity="1" friction="0.8 0.005 0.0001"/>'
)


def test_a_foot_sphere_rests_at_map_height_plus_radius_also_next_to_a_step_edge():
    course = make_course("steps", height_m=0.08, seed=1)
    row = course.heights[course.ny // 2]
    edge = np.flatnonzero(np.diff(row) > 0.01)[0] + 1  # first cell of the first riser top
    x_top = course.x_m[edge] + 0.015  # 1.5 cm onto the tread, the sphere overhangs nothing
    r = LITTLEDOG.foot_radius_m
    for x in (x_top, course.start[0]):
        z_map = float(course.height(x, 0.0))
        model, data, body = _probe_model(course, FOOT, (x, 0.0, z_map + r + 0.005))
        for _ in range(500):
            mujoco.mj_step(model, data)
        assert data.xpos[body][2] == pytest.approx(z_map + r, abs=5e-4)


def test_a_foot_dropped_off_a_tall_rock_under_load_lands_on_the_ground_not_in_it():
    # A heightfield is a union of prisms a cell (5 mm) wide: once a foot's centre is below the
    # surface, each prism's shallowest way out is sideways, the contact normals turn
    # horizontal and the foot stays sunk for good. A stance foot that slips off an 11.7 cm
    # rock hits the floor at sqrt(2 g h) = 1.5 m/s, pressed down by half the robot's weight;
    # the contacts must be stiff enough to stop it above its centre.
    course = make_course("flat", height_m=0.05, seed=0)
    r = LITTLEDOG.foot_radius_m
    x, y = course.goal - (0.05, 0.0)
    z_map = float(course.height(x, y))
    model, data, body = _probe_model(course, FOOT, (x, y, z_map + r + 1e-4))
    dof = model.body_dofadr[body]
    data.qvel[dof + 2] = -np.sqrt(2 * GRAVITY_M_S2 * 0.117)
    data.xfrc_applied[body, 2] = -0.5 * LITTLEDOG.total_mass_kg * GRAVITY_M_S2
    z_min = np.inf
    for _ in range(500):
        mujoco.mj_step(model, data)
        z_min = min(z_min, data.xpos[body][2])
    assert z_min > z_map + 0.25 * r
    assert data.xpos[body][2] == pytest.approx(z_map + r, abs=1e-3)


@pytest.mark.parametrize("load", [0.25, 0.5, 0.9, 1.2])
def test_a_loaded_foot_sticks_below_its_friction_limit_and_slides_above_it(load):
    # A stance foot is carried by its leg and cannot roll: the probe sphere slides only. Under
    # a quarter of the robot's weight and a sideways push of `load` times mu N it must hold
    # still (MuJoCo's default soft friction lets it creep: 11 mm in 2 s at half the limit),
    # and slide away once the push exceeds the limit.
    course = make_course("flat", height_m=0.05, seed=0)
    mu, mass = 0.8, LITTLEDOG.total_mass_kg / 4
    r = LITTLEDOG.foot_radius_m
    x, y = course.goal - (0.05, 0.0)  # away from where the parked robot lands
    z = float(course.height(x, y))
    foot = (
        f'<geom type="sphere" size="{r}" mass="{mass}" contype="2" conaffinity="1" '
        f'friction="{mu} 0.005 0.0001"/>'
    )
    slides = "".join(f'<joint type="slide" axis="{a}"/>' for a in ("1 0 0", "0 1 0", "0 0 1"))
    model, data, body = _probe_model(course, foot, (x, y, z + r), joints=slides)
    for _ in range(250):  # settle on the ground
        mujoco.mj_step(model, data)
    x0 = data.xpos[body][0]
    data.xfrc_applied[body, 0] = load * mu * mass * 9.81
    for _ in range(1000):  # 2 s
        mujoco.mj_step(model, data)
    drift_m = data.xpos[body][0] - x0
    if load < 1.0:
        assert abs(drift_m) < 5e-4
    else:
        assert drift_m > 0.05


@pytest.mark.parametrize("cls", ["barrier", "steps", "gap"])
def test_vertical_faces_stop_a_foot_moving_into_them(cls):
    course = make_course(cls, height_m=0.08, seed=0)
    row = course.heights[course.ny // 2]
    rise = np.flatnonzero(np.diff(row) > 0.02)
    k = rise[0] if cls != "gap" else rise[-1]  # the gap's far wall rises from the floor
    x_face = course.x_m[k + 1]  # first cell of the high side
    z_low = row[k]
    r = LITTLEDOG.foot_radius_m
    model, data, body = _probe_model(
        course, FOOT, (x_face - 0.05, 0.0, z_low + r + 1e-3), vel_x=0.5
    )
    x_max = -np.inf
    for _ in range(600):
        mujoco.mj_step(model, data)
        x_max = max(x_max, data.xpos[body][0])
    # The face is one cell (5 mm) wide; the sphere must not reach into the high side.
    assert x_max <= x_face - r + course.resolution
    assert data.xpos[body][2] < z_low + 0.03  # it did not climb or jump over


def test_the_trunk_touching_a_barrier_is_detected_before_it_passes_the_face():
    # MuJoCo caps the contacts of one geom pair, so a large box sliding on a dense heightfield
    # can tunnel through a wall; a trunk contact ends the trial as a fall, so what matters is
    # that the first touch is seen. The box flies in above the floor, below the barrier top.
    course = make_course("barrier", height_m=0.08, seed=0)
    row = course.heights[course.ny // 2]
    x_face = course.x_m[np.flatnonzero(np.diff(row) > 0.02)[0] + 1]
    half = LITTLEDOG.body_box_half_m
    box = (
        f'<geom name="box" type="box" size="{half[0]} {half[1]} {half[2]}" mass="1.8" '
        f'contype="2" conaffinity="1"/>'
    )
    model, data, body = _probe_model(
        course, box, (x_face - half[0] - 0.02, 0, half[2] + 0.03), vel_x=0.5
    )
    box_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "box")
    touched_at = None
    for _ in range(200):
        mujoco.mj_step(model, data)
        hits = [c for c in data.contact[: data.ncon] if box_id in (c.geom1, c.geom2)]
        if hits:
            touched_at = data.xpos[body][0]
            break
    assert touched_at is not None
    assert min(c.pos[0] for c in hits) >= x_face - 2 * course.resolution  # at the wall
    assert touched_at <= x_face - half[0] + course.resolution


def test_physics_adapter_maps_joints_in_leg_order():
    course = make_course("flat", height_m=0.05, seed=0)
    ph = Physics(build_model(course))
    q = np.arange(12, dtype=float).reshape(4, 3) * 0.01
    ph.place(np.array([0.3, 0.0, 0.3]), np.array([1.0, 0, 0, 0]), q)
    for leg, name in enumerate(("FL", "FR", "BL", "BR")):
        for k, joint in enumerate(("hip_rx", "hip_ry", "knee_ry")):
            jid = mujoco.mj_name2id(ph.model, mujoco.mjtObj.mjOBJ_JOINT, f"{name}_{joint}")
            assert ph.data.qpos[ph.model.jnt_qposadr[jid]] == q[leg, k]
    np.testing.assert_array_equal(ph.joint_angles(), q)
