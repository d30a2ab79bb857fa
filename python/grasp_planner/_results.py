"""Plans and analyses as Python objects with numpy fields, over the JSON documents the
command-line tools write (docs/grasp-plan.md, docs/grasp-format.md). The document stays the
source of truth: ``to_json()`` gives it back byte for byte, and every field here is read
from it."""

import numpy as np


def _rows(items, key):
    """(n, k) float64 array of ``item[key]`` over ``items``."""
    return np.array([item[key] for item in items], dtype=np.float64)


def _stiffness_matrix(contact):
    """A contact's fingertip stiffness (3, 3) N/m in the object frame: its stiffness_matrix,
    or the seed's three springs as R diag(k) Rᵀ with R = [normal, d1, normal × d1]."""
    if "stiffness_matrix" in contact:
        return np.asarray(contact["stiffness_matrix"], dtype=np.float64)
    n = np.asarray(contact["normal"], dtype=np.float64)
    d1 = np.asarray(contact["principal_direction"], dtype=np.float64)
    R = np.column_stack([n, d1, np.cross(n, d1)])
    return R @ np.diag(np.asarray(contact["stiffness"], dtype=np.float64)) @ R.T


def _pose(pose):
    """A {"rotation": 9 numbers row-major, "translation": 3} object as a 4×4 matrix."""
    if pose is None:
        return None
    X = np.eye(4)
    X[:3, :3] = np.asarray(pose["rotation"], dtype=np.float64).reshape(3, 3)
    X[:3, 3] = pose["translation"]
    return X


class ModelAnalysis:
    """One stiffness model of a grasp (the frictionless H^s or the frictional rolling H^r),
    about the grasp's reference point; see docs/grasp-format.md for each field.

    Attributes:
        defined: False when the model does not apply (H^s with tangential forces).
        hessian: (6, 6) float64, the stiffness [N/m, N, N·m] in [δp (m); δθ (rad)].
        eigenvalues: (6,) ascending; scaled_eigenvalues: (6,) of [δp; L δθ] (N/m).
        eigenvectors: (6, 6), column k for eigenvalues[k].
        min_eigenvalue, ranking_value: float (N/m) or None.
        stable: bool; weakest_mode: (6,) or None; force_range: dict or None.
        data: the document's object, as read.
    """

    def __init__(self, data):
        self.data = data
        self.defined = bool(data.get("defined", True))
        self.hessian = self._array("hessian")
        self.eigenvalues = self._array("eigenvalues")
        self.scaled_eigenvalues = self._array("scaled_eigenvalues")
        self.eigenvectors = self._array("eigenvectors")
        self.weakest_mode = self._array("weakest_mode")
        self.min_eigenvalue = data.get("min_eigenvalue")
        self.ranking_value = data.get("ranking_value")
        self.stable = bool(data.get("stable", False))
        self.force_range = data.get("force_range")

    def _array(self, key):
        value = self.data.get(key)
        return None if value is None else np.asarray(value, dtype=np.float64)

    def __repr__(self):
        return "<ModelAnalysis stable=%s min_eigenvalue=%s>" % (self.stable, self.min_eigenvalue)


class Analysis:
    """The stability analysis of one grasp (grasp-stability --json): both models, the slip
    checks, the verdict and the grip-force range.

    Attributes:
        frictionless, frictional: ModelAnalysis.
        verdict: "stable with or without friction", "stable with friction" or "unstable".
        grip_force: float (N); warnings: list of str; data: the whole document as a dict.
    """

    def __init__(self, document):
        self._document = document
        self.data = document.to_dict()
        self.frictionless = ModelAnalysis(self.data["frictionless"])
        self.frictional = ModelAnalysis(self.data["frictional"])
        self.verdict = self.data["verdict"]
        self.grip_force = self.data.get("grip_force")
        self.warnings = list(self.data.get("warnings", []))

    def to_json(self):
        """The text grasp-stability --json prints."""
        return self._document.to_json()

    def __repr__(self):
        return "<Analysis %s, λ_min(H^s) %s N/m>" % (self.verdict, self.frictionless.min_eigenvalue)


class Grasp:
    """One grasp of a plan. Arrays are float64, in the object frame O, metres and newtons;
    n is the number of contacts.

    Attributes:
        list: "grasps" (frictionless, ranked by H^s) or "frictional_grasps" (by H^r).
        rank: 1-based within its list; family: how the contact set was found.
        contact_positions, normals, forces, principal_directions: (n, 3).
        curvatures: (n, 2) [κ1 along d1, κ2] (1/m); fingertip_curvatures: (n,) κ_f (1/m).
        stiffness: (n, 3) [k_n, k_1, k_2] (N/m).
        fingertip_centers, approach_directions: (n, 3).
        ranking_value: λ_min of the ranked model (N/m); verdict: str.
        spin_mode: (6,) for two fingers, the spin about their line, which has no stiffness
        in the model and is left out of the ranking; else None. verdict_excluding_spin: the
        verdict apart from it (what the ranking reads for two fingers), or None.
        ranked_verdict: verdict_excluding_spin if there is a spin mode, else verdict.
        ferrari_canny: ε or None (with friction).
        robustness: with robust_samples > 0, a dict {samples, in_equilibrium, stable,
        stable_fraction, ranking_value_mean, ranking_value_q10, ferrari_canny_mean,
        ferrari_canny_q10} (docs/grasp-plan.md, "Robust metrics"); else None.
        frictionless, frictional: ModelAnalysis; force_range: the ranked model's range.
        reference_point: (3,); characteristic_length: L (m).
        URDF hands: hand_pose, pregrasp_hand_pose (4, 4) palm link in O; joint_positions,
        pregrasp_joint_positions, joint_torques: {joint name: value}; finger_links,
        finger_names: lists, the tip link and the hand file's finger at each contact.
        Otherwise those are None.
        data: the plan document's object for this grasp.
    """

    def __init__(self, data, list_name):
        self.data = data
        self.list = list_name
        contacts = data["contacts"]
        self.rank = data["rank"]
        self.family = data["family"]
        self.contact_positions = _rows(contacts, "position")
        self.normals = _rows(contacts, "normal")
        self.forces = _rows(contacts, "force")
        self.principal_directions = _rows(contacts, "principal_direction")
        self.curvatures = _rows(contacts, "curvatures")
        # κ_f, or 1/r where a contact gives its fingertip_radius (the grasp-file schema allows both).
        self.fingertip_curvatures = np.array(
            [c["fingertip_curvature"] if "fingertip_curvature" in c else 1.0 / c["fingertip_radius"] for c in contacts],
            dtype=np.float64)
        # The seed's three springs (n, 3) when every contact has them (None when a hand's
        # servos give coupled matrices), and the (n, 3, 3) matrices in any case.
        self.stiffness = _rows(contacts, "stiffness") if all("stiffness" in c for c in contacts) else None
        self.stiffness_matrices = np.array([_stiffness_matrix(c) for c in contacts])
        self.fingertip_centers = np.asarray(data["fingertip_centers"], dtype=np.float64)
        self.approach_directions = np.asarray(data["approach_directions"], dtype=np.float64)
        self.ranking_value = data["ranking_value"]
        self.verdict = data["verdict"]
        self.spin_mode = None if data.get("spin_mode") is None else np.asarray(data["spin_mode"], dtype=np.float64)
        self.verdict_excluding_spin = data.get("verdict_excluding_spin")
        self.ranked_verdict = self.verdict_excluding_spin if self.spin_mode is not None else self.verdict
        self.ferrari_canny = data.get("ferrari_canny_epsilon")
        self.robustness = data.get("robustness")
        # With a weight: {"max_weight", "max_mass", "grip_force_needed", "holds_the_weight"}.
        self.holds = data.get("holds")
        self.frictionless = ModelAnalysis(data["frictionless"])
        self.frictional = ModelAnalysis(data["frictional"])
        ranked = self.frictionless if list_name == "grasps" else self.frictional
        self.force_range = ranked.force_range
        self.reference_point = np.asarray(data["reference_point"], dtype=np.float64)
        self.characteristic_length = data["characteristic_length"]
        self.hand_pose = _pose(data.get("hand_pose"))
        self.pregrasp_hand_pose = _pose(data.get("pregrasp_hand_pose"))
        self.joint_positions = data.get("joint_positions")
        self.pregrasp_joint_positions = data.get("pregrasp_joint_positions")
        self.joint_torques = data.get("joint_torques")
        self.finger_links = data.get("finger_links")
        self.finger_names = data.get("finger_names")

    def grasp_file(self):
        """The grasp in the grasp-file schema (docs/grasp-format.md), as a dict:
        what analyze_grasp() and grasp-stability take."""
        grasp = {"contacts": self.data["contacts"], "reference_point": self.data["reference_point"],
                 "characteristic_length": self.characteristic_length}
        for key in ("external_load", "friction", "max_normal_force"):
            if self.data.get(key) is not None:
                grasp[key] = self.data[key]
        return grasp

    def world_pose(self, X_WO):
        """The palm pose in the world (4, 4) for an object at X_WO (4, 4) in the world:
        X_WO @ hand_pose. Raises ValueError for a grasp without a hand pose."""
        if self.hand_pose is None:
            raise ValueError("grasp %d of %s has no hand_pose: plan with a URDF hand" % (self.rank, self.list))
        return np.asarray(X_WO, dtype=np.float64) @ self.hand_pose

    def __repr__(self):
        value = "none" if self.ranking_value is None else "%.6g N/m" % self.ranking_value
        return "<Grasp %s #%d %s, %s, ranking value %s>" % (
            self.list, self.rank, self.family, self.ranked_verdict, value)


class Plan:
    """A plan: the grasp-plan JSON (docs/grasp-plan.md) with its grasps as Grasp objects.

    Attributes:
        status: "success", "no_stable_grasp", "no_grasp", "time_limit", "invalid_mesh" or
            "cancelled" (a C++ caller's cancel flag; Python's Ctrl-C raises KeyboardInterrupt);
        message: why, when not a success; warnings: list of str.
        grasps: the frictionless grasps, best first; frictional_grasps: with friction.
        recommended: the grasps to execute, in order (both lists; only stable ones).
        best: recommended[0], or None.
        reference_point: (3,) m; characteristic_length: L (m).
        stats, mesh, hand, request: the document's objects (dicts).
        data: the whole document as a dict.
    """

    def __init__(self, document):
        # The document was validated when it was read (ParsePlanJson in C++): every field
        # read here is present, of its type and consistent, so reading it cannot fail.
        self._document = document
        self.data = document.to_dict()
        d = self.data
        self.status = d["status"]
        self.message = d["message"]
        self.warnings = list(d.get("warnings", []))
        self.stats, self.mesh, self.hand, self.request = d["stats"], d["mesh"], d["hand"], d["request"]
        self.reference_point = np.asarray(d["reference_point"], dtype=np.float64)
        self.characteristic_length = d["characteristic_length"]
        # The weight the grasps carry ({"mass", "force", "point"}), or None.
        self.load = d.get("load")
        self.grasps = [Grasp(g, "grasps") for g in d["grasps"]]
        self.frictional_grasps = [Grasp(g, "frictional_grasps") for g in d["frictional_grasps"]]
        lists = {"grasps": self.grasps, "frictional_grasps": self.frictional_grasps}
        self.recommended = [lists[r["list"]][r["rank"] - 1] for r in d["recommended"]]

    @property
    def best(self):
        return self.recommended[0] if self.recommended else None

    @property
    def is_success(self):
        return self.status == "success"

    def to_json(self):
        """The plan as grasp-plan -o writes it (the same text for the same plan)."""
        return self._document.to_json()

    def save(self, path):
        """Writes to_json() to ``path`` atomically (no half-written file)."""
        self._document.save(str(path))

    def __repr__(self):
        return "<Plan %s: %d grasps, %d frictional, %d recommended>" % (
            self.status, len(self.grasps), len(self.frictional_grasps), len(self.recommended))
