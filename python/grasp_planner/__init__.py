"""grasp_planner: ranked, collision-free grasps of an object mesh for multifingered hands,
ranked by the stability of Yamada et al.'s 3D spring model (docs/python.md).

    import grasp_planner as gp
    mesh = gp.load_mesh("mustard_bottle.obj")            # or gp.Mesh(V, F)
    plan = gp.plan(mesh, gp.Hand(fingers=3), top=5)
    best = plan.best                                     # a Grasp, or None
    best.contact_positions, best.forces                  # (n, 3) numpy arrays, m and N

Units are SI throughout (m, N, N/m, rad) and every array is in the object's frame O. Bad
input raises ValueError (a value: the message names the file, field or value) or TypeError
(an argument of the wrong type or dtype), with the library's message. The planner releases
the GIL while it works.
"""

import json as _json

import numpy as _np

from . import _core
from ._core import Hand, Mesh, Object, Table, load_mesh
from ._results import Analysis, Grasp, ModelAnalysis, Plan

__all__ = ["Mesh", "Hand", "Table", "Object", "Plan", "Grasp", "Analysis", "ModelAnalysis",
           "load_mesh", "plan", "analyze_grasp", "plan_from_json", "load_plan"]


def plan(target, hand=None, **request):
    """Plans grasps of `hand` on `target` and returns a Plan (the grasp-plan JSON as objects).

    target: a Mesh (prepared for this plan, as grasp-plan does) or an Object (prepared once,
        for many plans).
    hand: a Hand; default Hand() (three ideal fingertips of 10 mm).
    Keyword arguments (grasp-plan's flags; defaults are the library's):
        top (10): grasps per list, best first; candidates (20000): the ranking budget;
        min_separation (m, default the tip radius); seed (1); threads (0: OpenMP's default;
        the output does not depend on it); time_limit (s, 0 for none);
        table: a Table in place of the hand's; site_spacing (m, 0 automatic), target_sites,
        max_normal_tilt_deg, penetration_tolerance (m), min_force_share;
        mass (kg) or density (kg/m³), and gravity (3,) m/s² in the mesh's frame: the object's
        weight, which every grasp must carry (Plan.load, Grasp.holds);
        robust_samples (0: none; Dex-Net uses 25), robust_position_sigma (m, 0.005),
        robust_normal_sigma_deg (0), robust_curvature_sigma (0), robust_friction_sigma (0.1):
        each grasp's ranking under perturbed contacts (Grasp.robustness).
    Raises ValueError naming the field for a bad request or hand; TypeError for a target
    that is neither a Mesh nor an Object. Expected outcomes (no grasp, none stable, the
    time limit) are in Plan.status and Plan.message. Ctrl-C stops a running plan within a
    block of its work and raises KeyboardInterrupt.
    """
    return Plan(_core.plan_document(target, hand if hand is not None else Hand(), **request))


# The request's defaults as the library has them (GraspPlanRequest{}), for help(plan).
plan.__doc__ += "\n    The call it makes, with the library's defaults:\n        " + \
    _core.plan_document.__doc__.splitlines()[0] + "\n"


def plan_from_json(text, source="plan JSON"):
    """A Plan from grasp-plan's JSON text (what Plan.to_json() and grasp-plan -o write).
    Raises ValueError for text that is not JSON or not a plan."""
    return Plan(_core.plan_from_json(text, source))


def load_plan(path):
    """A Plan from a file grasp-plan -o wrote. Raises ValueError naming the file."""
    path = str(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise ValueError("%s: cannot read: %s" % (path, e.strerror)) from None
    return plan_from_json(text, path)


# The grasp-file contact fields and the array shape each takes per contact.
_CONTACT_FIELDS = (("position", "positions", 3), ("normal", "normals", 3),
                   ("principal_direction", "principal_directions", 3), ("curvatures", "curvatures", 2),
                   ("fingertip_curvature", "fingertip_curvature", 1), ("force", "forces", 3))


def _checked(name, value, n, width):
    """`value` as an (n, width) float64 array (a row broadcast to n contacts), finite."""
    try:
        a = _np.asarray(value, dtype=_np.float64)
    except (TypeError, ValueError):
        raise TypeError("%s: expected numbers, got %r" % (name, type(value).__name__)) from None
    if a.ndim <= 1:  # one number per contact (width 1), or one row for every contact
        a = a.reshape(-1, 1) if width == 1 else a.reshape(1, -1)
    if a.shape == (1, width):
        a = _np.broadcast_to(a, (n, width))
    if a.shape != (n, width):
        raise ValueError("%s: expected shape (%d, %d) for %d contacts, got %s" % (name, n, width, n, a.shape))
    bad = _np.argwhere(~_np.isfinite(a))
    if len(bad):
        i, k = bad[0]
        raise ValueError("%s[%d]: %r is not finite" % (name, i, a[i, k]))
    return a


def analyze_grasp(contacts=None, *, reference_point=None, characteristic_length=None, positions=None,
                  normals=None, principal_directions=None, curvatures=None, forces=None, stiffness=None,
                  stiffness_matrices=None, fingertip_curvature=None, external_load=None, friction=None,
                  max_normal_force=None, grip_force_range=True):
    """The stability analysis of a grasp, both models (what grasp-stability --json does).

    Give the contacts either as `contacts` (a list of dicts in the grasp-file schema,
    docs/grasp-format.md; a whole grasp-file dict; or a Grasp of a plan), or as arrays,
    one row per contact (n contacts), in the object frame:
        positions (n, 3) m; normals (n, 3) unit, outward; principal_directions (n, 3) unit,
        tangent (d1); curvatures (n, 2) [κ1 along d1, κ2] 1/m, convex > 0;
        fingertip_curvature (n,) or one number, κ_f (1/m); stiffness (n, 3) or (3,)
        [k_n, k_1, k_2] N/m, or stiffness_matrices (n, 3, 3) or (3, 3) coupled fingertip
        stiffness in the object frame (N/m); forces (n, 3) N, pushing (force · normal ≤ 0).
    external_load: {"force": (3,) N, "point": (3,) m} a constant load (the object's weight at
    its centre of mass); friction: μ for its load capacity (docs/grasp-format.md);
    max_normal_force: the hand's largest force per contact (N), where the grip-force scan
    stops (a plan's grasps carry their hand's).
    reference_point (3,) m: the point the Hessians are about; default the origin (with a
    warning, as grasp-stability). characteristic_length: L (m) of the ranking value.
    grip_force_range: also scan the stable range of the grip force.
    Raises ValueError naming the field (a non-unit normal, a pulling force, ...).
    """
    arrays = {"positions": positions, "normals": normals, "principal_directions": principal_directions,
              "curvatures": curvatures, "forces": forces, "fingertip_curvature": fingertip_curvature}
    if stiffness is not None and stiffness_matrices is not None:
        raise TypeError("analyze_grasp: give stiffness or stiffness_matrices, not both")
    if isinstance(contacts, Grasp):
        contacts = contacts.grasp_file()
    if isinstance(contacts, dict):
        grasp = dict(contacts)
    elif contacts is not None:
        if any(v is not None for v in arrays.values()) or stiffness is not None or stiffness_matrices is not None:
            raise TypeError("analyze_grasp: give the contacts as `contacts` or as arrays, not both")
        grasp = {"contacts": list(contacts)}
    else:
        missing = [k for k, v in arrays.items() if v is None]
        if stiffness is None and stiffness_matrices is None:
            missing.append("stiffness")
        if missing:
            raise TypeError("analyze_grasp: missing contact arrays: %s" % ", ".join(missing))
        n = _np.shape(positions)[0] if _np.ndim(positions) == 2 else -1
        if n < 0:
            raise ValueError("positions: expected shape (n, 3), got %s" % (_np.shape(positions),))
        columns = {field: _checked(name, arrays[name], n, width) for field, name, width in _CONTACT_FIELDS}
        grasp = {"contacts": [{field: (float(columns[field][i, 0]) if width == 1 else columns[field][i].tolist())
                               for field, _, width in _CONTACT_FIELDS} for i in range(n)]}
        if stiffness is not None:
            k = _checked("stiffness", stiffness, n, 3)
            for i, c in enumerate(grasp["contacts"]):
                c["stiffness"] = k[i].tolist()
        else:
            K = _np.asarray(stiffness_matrices, dtype=_np.float64)
            if K.shape == (3, 3):
                K = _np.broadcast_to(K, (n, 3, 3))
            if K.shape != (n, 3, 3):
                raise ValueError("stiffness_matrices: expected shape (%d, 3, 3), got %s" % (n, K.shape))
            if not _np.isfinite(K).all():
                raise ValueError("stiffness_matrices: not finite")
            for i, c in enumerate(grasp["contacts"]):
                c["stiffness_matrix"] = K[i].tolist()
    if reference_point is not None:
        grasp["reference_point"] = _checked("reference_point", reference_point, 1, 3)[0].tolist()
    if characteristic_length is not None:
        grasp["characteristic_length"] = characteristic_length
    if external_load is not None:
        grasp["external_load"] = {k: _checked("external_load." + k, v, 1, 3)[0].tolist()
                                  for k, v in dict(external_load).items()}
    if friction is not None:
        grasp["friction"] = float(friction)
    if max_normal_force is not None:
        grasp["max_normal_force"] = float(max_normal_force)
    try:
        text = _json.dumps(grasp, allow_nan=False, default=_json_default)
    except ValueError:
        raise ValueError("analyze_grasp: the contacts have a non-finite number (NaN or Inf)") from None
    return Analysis(_core.analyze_grasp_document(text, "analyze_grasp", grip_force_range))


def _json_default(value):
    """numpy scalars and arrays in a contacts dict, as JSON values."""
    if isinstance(value, _np.ndarray):
        return value.tolist()
    if isinstance(value, (_np.floating, _np.integer)):
        return value.item()
    raise TypeError("analyze_grasp: %r is not a number or a list of numbers" % (value,))
