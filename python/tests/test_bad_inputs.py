"""The bad inputs of docs/bad-inputs.md that apply to the API raise ValueError (a bad value:
the message names the file, field or value) or TypeError (a wrong type), never crash."""
import json
import pathlib

import numpy as np
import pytest

import grasp_planner as gp
from conftest import MUSTARD, SOURCE_DIR

DATA = pathlib.Path(__file__).parent / "data"


def raises(error, text, call, *args, **kwargs):
    with pytest.raises(error) as e:
        call(*args, **kwargs)
    assert text in str(e.value), str(e.value)


@pytest.mark.parametrize("isolated", [True, False])
def test_bad_mesh_files(tmp_path, isolated):
    def write(name, content):
        path = tmp_path / name
        path.write_bytes(content if isinstance(content, bytes) else content.encode())
        return str(path)
    load = lambda path, **kw: gp.load_mesh(path, isolated=isolated, **kw)  # noqa: E731
    raises(ValueError, "nope.obj: no such file", load, str(tmp_path / "nope.obj"))
    raises(ValueError, "is a directory, not a mesh file", load, str(tmp_path))
    raises(ValueError, "empty.obj: is empty", load, write("empty.obj", ""))
    raises(ValueError, "garbage.obj: ", load, write("garbage.obj", bytes(range(256)) * 4))
    raises(ValueError, "unsupported format '.xyz'", load, write("points.xyz", "1 2 3\n"))
    raises(ValueError, "only points or lines", load, write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"))
    raises(ValueError, "non-finite coordinate", load,
           write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n"))
    raises(ValueError, "every face is degenerate", load, write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"))
    raises(ValueError, "unknown length unit 'furlong'", load, str(MUSTARD), units="furlong")
    raises(ValueError, "scale 0 must be positive", load, str(MUSTARD), scale=0.0)


def test_a_file_that_crashes_assimp_is_an_error_with_the_isolated_import():
    # assimp 5.2 reads out of bounds on this OFF file and dies (fuzz_mesh_import): the child
    # process dies instead of Python.
    raises(ValueError, "cannot import: assimp's importer crashed", gp.load_mesh, str(DATA / "importer_crash.off"))


def test_millimetres_read_as_metres_warn():
    mesh = gp.load_mesh(str(MUSTARD), scale=1000.0)
    assert any("units that give a graspable size: mm" in w for w in mesh.report()["warnings"])


def test_bad_hands():
    raises(ValueError, "hand.fingers = 7: must be 2 to 5", gp.Hand, fingers=7)
    raises(ValueError, "hand.fingers = 0", gp.Hand, fingers=0)
    raises(ValueError, "hand.tip_radius = -0.01", gp.Hand, tip_radius=-0.01)
    raises(ValueError, "hand.friction = -1", gp.Hand, friction=-1.0)
    raises(ValueError, "hand.grip_force", gp.Hand, grip_force=0.0)
    raises(ValueError, "hand.max_grip_force = 4: must be a finite force (N) of at least grip_force (5 N)", gp.Hand,
           max_grip_force=4.0)
    raises(ValueError, "hand.max_grip_force = inf", gp.Hand, max_grip_force=float("inf"))
    raises(ValueError, "hand.stiffness: expected 3 numbers", gp.Hand, stiffness=[1000, 1000])
    raises(ValueError, "hand.stiffness = nan: must be finite", gp.Hand, stiffness=[1000, float("nan"), 1])
    raises(TypeError, "hand.stiffness: expected 3 numbers, got <class 'str'>", gp.Hand, stiffness="abc")
    raises(TypeError, "", gp.Hand, fingers="three")
    raises(TypeError, "", gp.Hand, 3)  # keyword arguments only
    raises(ValueError, "table.normal: must not be zero", gp.Table, 0.0, [0, 0, 0])
    raises(ValueError, "table.offset = nan", gp.Table, float("nan"))


def test_max_grip_force_defaults():
    # Ideal fingertips: 4 grip forces unless given; a URDF hand: none (its effort limits bound it).
    assert gp.Hand().max_grip_force == 20.0 and gp.Hand(grip_force=2.0).max_grip_force == 8.0
    assert gp.Hand(max_grip_force=7.5).max_grip_force == 7.5 and gp.Hand().to_dict()["max_grip_force"] == 20.0
    allegro = str(SOURCE_DIR / "hands" / "allegro_right" / "hand.json")
    assert gp.Hand.from_file(allegro).max_grip_force is None
    assert gp.Hand.from_file(allegro, max_grip_force=30.0).max_grip_force == 30.0


def test_bad_hand_files(tmp_path):
    def hand_file(content):
        path = tmp_path / "hand.json"
        path.write_text(content)
        return str(path)
    raises(ValueError, "tip_radus: unknown field", gp.Hand.from_file, hand_file('{"tip_radus": 0.01}'))
    raises(ValueError, "fingers: expected a number", gp.Hand.from_file, hand_file('{"fingers": "three"}'))
    raises(ValueError, "not valid JSON", gp.Hand.from_file, hand_file('{"tip_radius": 1e999}'))
    raises(ValueError, "hand.fingers = 7", gp.Hand.from_file, hand_file('{"fingers": 7}'))
    raises(ValueError, "no-hand.json", gp.Hand.from_file, str(tmp_path / "no-hand.json"))
    raises(ValueError, "hand.json: hand.friction = -1", gp.Hand.from_file, hand_file("{}"), friction=-1.0)
    urdf_hand = json.loads((SOURCE_DIR / "hands" / "franka_hand" / "hand.json").read_text())
    urdf_hand["urdf"] = str(SOURCE_DIR / "hands" / "franka_hand" / "franka_hand.urdf")
    urdf_hand["palm_link"] = "no_such_link"
    raises(ValueError, "palm_link = 'no_such_link': no such link", gp.Hand.from_file, hand_file(json.dumps(urdf_hand)))


def test_bad_requests_and_targets(mustard):
    hand = gp.Hand()
    raises(ValueError, "request.top_k = 0", gp.plan, mustard, hand, top=0)
    raises(ValueError, "request.max_candidates = 0", gp.plan, mustard, hand, candidates=0)
    raises(ValueError, "request.threads = -1", gp.plan, mustard, hand, threads=-1)
    raises(ValueError, "request.time_limit = nan", gp.plan, mustard, hand, time_limit=float("nan"))
    raises(ValueError, "request.time_limit = -1", gp.plan, mustard, hand, time_limit=-1.0)
    raises(TypeError, "", gp.plan, mustard, hand, seed=-1)
    raises(TypeError, "", gp.plan, mustard, hand, no_such_option=1)
    raises(TypeError, "the target must be a Mesh or a prepared Object", gp.plan, "mesh.obj", hand)
    raises(ValueError, "tip_radius = nan", gp.Object, mustard, float("nan"))


def test_bad_grasps():
    contact = {"position": [0.05, 0, 0], "normal": [1, 0, 0], "principal_direction": [0, 1, 0],
               "curvatures": [20, 20], "fingertip_curvature": 100, "stiffness": [1000, 1000, 1000],
               "force": [-5, 0, 0]}
    other = dict(contact, position=[-0.05, 0, 0], normal=[-1, 0, 0], force=[5, 0, 0])
    ok = gp.analyze_grasp([contact, other], reference_point=[0, 0, 0])
    assert ok.verdict in ("stable with or without friction", "stable with friction", "unstable")
    raises(ValueError, "at least 2 contacts; got 1", gp.analyze_grasp, [contact])
    raises(ValueError, "contacts[0].normal = [2, 0, 0] is not unit length", gp.analyze_grasp,
           [dict(contact, normal=[2, 0, 0]), other])
    raises(ValueError, "pulls the object", gp.analyze_grasp, [dict(contact, force=[5, 0, 0]), other])
    raises(ValueError, 'contacts[0]: missing field "normal"', gp.analyze_grasp,
           [{k: v for k, v in contact.items() if k != "normal"}, other])
    raises(ValueError, "contacts[0].colour: unknown field", gp.analyze_grasp, [dict(contact, colour="red"), other])
    raises(ValueError, "contacts[0].force[2]: expected a number", gp.analyze_grasp,
           [dict(contact, force=[-5, 0, "x"]), other])
    raises(ValueError, "sum to zero", gp.analyze_grasp, [dict(contact, fingertip_curvature=-20), other])
    raises(ValueError, "characteristic_length", gp.analyze_grasp, [contact, other], characteristic_length=-1)
    raises(ValueError, "non-finite", gp.analyze_grasp, [dict(contact, force=[-5, 0, float("nan")]), other])
    # arrays
    P = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    arrays = dict(positions=P, normals=P / 0.05, principal_directions=[[0, 1, 0], [0, 1, 0]], curvatures=[20, 20],
                  forces=-100 * P, stiffness=[1000, 1000, 1000], fingertip_curvature=100)
    assert gp.analyze_grasp(**arrays, reference_point=[0, 0, 0]).to_json() == ok.to_json()
    raises(ValueError, "forces: expected shape (2, 3) for 2 contacts, got (3, 3)", gp.analyze_grasp,
           **dict(arrays, forces=np.zeros((3, 3))))
    raises(ValueError, "positions[1]: inf is not finite", gp.analyze_grasp,
           **dict(arrays, positions=np.array([[0.05, 0, 0], [np.inf, 0, 0]])))
    raises(TypeError, "missing contact arrays: forces", gp.analyze_grasp, **dict(arrays, forces=None))
    raises(TypeError, "not both", gp.analyze_grasp, [contact, other], positions=P)


def test_bad_plan_json(tmp_path):
    raises(ValueError, "not valid JSON", gp.plan_from_json, "{")
    raises(ValueError, "not a plan: missing field 'status'", gp.plan_from_json, "{}")
    raises(ValueError, "plan.json: cannot read", gp.load_plan, tmp_path / "plan.json")
    raises(ValueError, "a plan is a JSON object", gp.plan_from_json, "[]")


def test_save_into_a_missing_directory_writes_nothing(tmp_path, mustard):
    plan = gp.plan(mustard, gp.Hand(), top=1)
    raises(ValueError, "does not exist", plan.save, tmp_path / "missing" / "plan.json")
    assert list(tmp_path.iterdir()) == []
