// grasp_planner._core: the C++ half of the Python package (python/grasp_planner/). It binds
// the library's own entry points (mesh loading, hands, the prepared object, PlanGrasps(),
// AnalyzeGrasp()) and hands results to Python as the documents the command-line tools
// write (apps/plan_json.h, apps/grasp_json.h), so Python and the CLI share one schema and
// one serializer. Bindings only: no planning or physics here (docs/python.md).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/numpy.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <future>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "apps/file_io.h"
#include "apps/grasp_json.h"
#include "apps/isolated_import.h"
#include "apps/mesh_report_io.h"
#include "apps/plan_json.h"
#include "geometry/mesh_loader.h"
#include "planner/grasp_planner.h"
#include "planner/object_model.h"

namespace py = pybind11;
using grasp::planner::HandModel;

namespace {

/// A loaded mesh and what the plan JSON's `mesh` object says of its origin.
struct Mesh {
  grasp::geometry::LoadedMesh loaded;
  std::string file;         ///< the path as given, or the name of an in-memory mesh.
  double units_scale{1.0};  ///< metres per file unit.
};

/// A prepared object (planner::ObjectModel) and the mesh it was prepared from.
struct Object {
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const grasp::planner::ObjectModel> model;
};

/// A JSON document of the library's schemas (a plan, an analysis, a mesh report).
struct Document {
  nlohmann::json json;
};

/// The Python value of a JSON value: dict, list, str, int, float, bool or None.
py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out(j.size());
      for (std::size_t i = 0; i < j.size(); ++i) out[i] = ToPython(j[i]);
      return std::move(out);
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = ToPython(it.value());
      return std::move(out);
    }
    default: throw std::runtime_error("unexpected JSON value");
  }
}

/// "float64", "int32", ...: a dtype's name for messages.
std::string DtypeName(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

/// The array behind `value` (any object numpy takes: ndarray, list, ...), checked to be
/// (n, 3) with a dtype of one of `kinds` ('f' float, 'i' signed, 'u' unsigned integer).
/// An ndarray is used as it is (any strides, no copy); anything else is converted once.
/// @throws py::type_error for another dtype; py::value_error for another shape.
py::array CheckedArray(const py::handle& value, const char* name, const std::string& kinds) {
  py::array a = py::array::ensure(value);
  if (!a) throw py::type_error(std::string(name) + ": expected an array of shape (n, 3), got " +
                               py::str(py::type::of(value)).cast<std::string>());
  const char kind = a.dtype().kind();
  if (kinds.find(kind) == std::string::npos)
    throw py::type_error(std::string(name) + ": dtype " + DtypeName(a) + " is not supported (" +
                         (kinds == "f" ? "float64 or float32" : kinds == "iu" ? "an integer dtype" : "numbers") +
                         " expected)");
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw py::value_error(std::string(name) + ": expected shape (n, 3), got " + shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  return a;
}

/// Copies an (n, 3) array of element type S into `out`, reading it through its strides: the
/// one copy a mesh array makes on its way into the library.
template <class S, class Matrix>
void CopyRows(const py::array& a, Matrix* out, const char* name) {
  const auto view = a.unchecked<S, 2>();
  out->resize(view.shape(0), 3);
  using T = typename Matrix::Scalar;
  for (py::ssize_t i = 0; i < view.shape(0); ++i)
    for (py::ssize_t k = 0; k < 3; ++k) {
      const S v = view(i, k);
      if constexpr (std::is_integral_v<T>) {
        if (v < S{0} || static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
          throw py::value_error(std::string(name) + "[" + std::to_string(i) + ", " + std::to_string(k) + "] = " +
                                std::to_string(v) + ": must be a vertex index from 0");
      }
      (*out)(i, k) = static_cast<T>(v);
    }
}

/// Vertices (n, 3) in metres: float64 or float32, any strides.
Eigen::MatrixX3d ToVertices(const py::handle& value) {
  const py::array a = CheckedArray(value, "vertices", "f");
  Eigen::MatrixX3d V;
  if (a.dtype().is(py::dtype::of<double>())) {
    CopyRows<double>(a, &V, "vertices");
  } else if (a.dtype().is(py::dtype::of<float>())) {
    CopyRows<float>(a, &V, "vertices");
  } else {
    throw py::type_error("vertices: dtype " + DtypeName(a) + " is not supported (float64 or float32 expected)");
  }
  return V;
}

/// Faces (m, 3), zero-based vertex indices: any integer dtype, any strides.
Eigen::MatrixX3i ToFaces(const py::handle& value) {
  const py::array a = CheckedArray(value, "faces", "iu");
  Eigen::MatrixX3i F;
  switch (a.dtype().itemsize() * (a.dtype().kind() == 'i' ? 1 : -1)) {
    case 8: CopyRows<std::int64_t>(a, &F, "faces"); break;
    case 4: CopyRows<std::int32_t>(a, &F, "faces"); break;
    case 2: CopyRows<std::int16_t>(a, &F, "faces"); break;
    case 1: CopyRows<std::int8_t>(a, &F, "faces"); break;
    case -8: CopyRows<std::uint64_t>(a, &F, "faces"); break;
    case -4: CopyRows<std::uint32_t>(a, &F, "faces"); break;
    case -2: CopyRows<std::uint16_t>(a, &F, "faces"); break;
    case -1: CopyRows<std::uint8_t>(a, &F, "faces"); break;
    default: throw py::type_error("faces: dtype " + DtypeName(a) + " is not supported");
  }
  return F;
}

/// A finite number, or a ValueError naming the field.
double Finite(double value, const char* name) {
  if (!std::isfinite(value)) throw py::value_error(std::string(name) + " = " + std::to_string(value) + ": must be finite");
  return value;
}

Eigen::Vector3d ToVector3(const py::handle& value, const char* name) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Array a = Array::ensure(value);  // null (the error cleared) for what is not numbers
  if (!a) throw py::type_error(std::string(name) + ": expected 3 numbers, got " +
                               py::str(py::type::of(value)).cast<std::string>());
  if (a.ndim() != 1 || a.shape(0) != 3) throw py::value_error(std::string(name) + ": expected 3 numbers");
  Eigen::Vector3d v(a.at(0), a.at(1), a.at(2));
  for (int k = 0; k < 3; ++k) Finite(v[k], name);
  return v;
}

/// The table half-space n̂ · x ≤ offset, with n̂ the unit up direction (normalised here,
/// as grasp-plan's --table-normal is).
grasp::planner::TablePlane MakeTable(double offset, const py::handle& normal) {
  const Eigen::Vector3d up = ToVector3(normal, "table.normal");
  if (up.norm() < 1e-12) throw py::value_error("table.normal: must not be zero");
  return grasp::planner::TablePlane{up.normalized(), Finite(offset, "table.offset")};
}

grasp::planner::GraspPlanRequest MakeRequest(int top, int candidates, std::optional<double> min_separation,
                                             std::uint64_t seed, int threads, double time_limit, double site_spacing,
                                             int target_sites, double max_normal_tilt_deg,
                                             double penetration_tolerance, double min_force_share,
                                             std::optional<double> mass = std::nullopt,
                                             std::optional<double> density = std::nullopt,
                                             const py::object& gravity = py::none(),
                                             const grasp::planner::RobustnessSettings& robustness = {}) {
  grasp::planner::GraspPlanRequest request;
  request.robustness = robustness;
  request.mass = mass;
  request.density = density;
  if (!gravity.is_none()) {
    if (!mass && !density) throw py::value_error("gravity needs mass or density");
    request.gravity = ToVector3(gravity, "gravity");
  }
  request.top_k = top;
  request.max_candidates = candidates;
  request.min_separation = min_separation;
  request.seed = seed;
  request.threads = threads;
  request.time_limit = time_limit;
  request.site_spacing = site_spacing;
  request.target_sites = target_sites;
  request.max_normal_tilt_deg = max_normal_tilt_deg;
  request.penetration_tolerance = penetration_tolerance;
  request.min_force_share = min_force_share;
  grasp::planner::ValidateRequest(request);
  return request;
}

/// PlanGrasps() as Ctrl-C expects it: the plan runs on a worker thread, without the GIL,
/// while the calling thread wakes every 20 ms to take the GIL and run Python's signal
/// handlers (PyErr_CheckSignals: they run only on the main thread). When one raises
/// (KeyboardInterrupt), the request's cancel flag is set, the plan stops at its next check
/// (GraspPlanRequest::cancel; the BVH build of a plan from a Mesh is not interrupted), and
/// the Python exception is raised here. The worker's own exception is rethrown otherwise.
grasp::planner::GraspPlanResult PlanInterruptibly(std::atomic<bool>* cancel,
                                                  const std::function<grasp::planner::GraspPlanResult()>& plan) {
  std::packaged_task<grasp::planner::GraspPlanResult()> task(plan);
  std::future<grasp::planner::GraspPlanResult> done = task.get_future();
  bool interrupted = false;
  {
    const py::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (done.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
      const py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {  // the error (KeyboardInterrupt) stays set on this thread
        interrupted = true;
        break;
      }
    }
    if (interrupted) cancel->store(true);
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  return done.get();
}

/// Plans on `object` (a Mesh: prepared by the plan, as grasp-plan does; or a prepared
/// Object) without the GIL, and returns the plan JSON of grasp-plan.
Document Plan(const py::object& target, const HandModel& hand_in, const grasp::planner::GraspPlanRequest& request,
              const std::optional<grasp::planner::TablePlane>& table) {
  HandModel hand = hand_in;
  if (table) hand.table = *table;
  grasp::planner::ValidateHand(hand);
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const grasp::planner::ObjectModel> model;
  if (py::isinstance<Object>(target)) {
    const Object& object = target.cast<const Object&>();
    mesh = object.mesh;
    model = object.model;
  } else if (py::isinstance<Mesh>(target)) {
    mesh = target.cast<std::shared_ptr<Mesh>>();
  } else {
    throw py::type_error("plan: the target must be a Mesh or a prepared Object, not " +
                         py::str(py::type::of(target)).cast<std::string>());
  }
  std::atomic<bool> cancel{false};
  grasp::planner::GraspPlanRequest interruptible = request;
  interruptible.cancel = &cancel;
  const grasp::planner::GraspPlanResult result = PlanInterruptibly(&cancel, [&] {
    return model ? grasp::planner::PlanGrasps(*model, hand, interruptible)
                 : grasp::planner::PlanGrasps(mesh->loaded.mesh, hand, interruptible);
  });
  const grasp::io::PlannedMeshInfo info{mesh->file, mesh->units_scale,
                                        static_cast<long>(mesh->loaded.mesh.num_faces()),
                                        mesh->loaded.report.warnings};
  return Document{grasp::io::PlanToJson(result, info, hand, request)};
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "The C++ core of grasp_planner (bindings of the library); use the grasp_planner package.";

  py::class_<Mesh, std::shared_ptr<Mesh>>(m, "Mesh", R"doc(
A triangle mesh in metres, welded and checked (geometry::MakeMesh / LoadMesh).

Mesh(vertices, faces, name="mesh")
    vertices: (n, 3) float64 or float32 array (m), any strides; copied once.
    faces: (m, 3) integer array of zero-based vertex indices, any integer dtype.
    Raises TypeError for another dtype, ValueError for another shape, an index out of
    range or a non-finite coordinate.
Use load_mesh() to read a file.)doc")
      .def(py::init([](const py::object& vertices, const py::object& faces, const std::string& name) {
             Eigen::MatrixX3d V = ToVertices(vertices);
             Eigen::MatrixX3i F = ToFaces(faces);
             auto mesh = std::make_shared<Mesh>();
             mesh->file = name;
             {
               const py::gil_scoped_release release;
               mesh->loaded = grasp::geometry::MakeMesh(V, F, name);
             }
             return mesh;
           }),
           py::arg("vertices"), py::arg("faces"), py::arg("name") = "mesh")
      .def_property_readonly(
          "vertices",
          [](const Mesh& self) {
            const auto& mesh = self.loaded.mesh;
            py::array_t<double> out({static_cast<py::ssize_t>(mesh.num_vertices()), py::ssize_t{3}});
            auto w = out.mutable_unchecked<2>();
            for (Eigen::Index i = 0; i < mesh.num_vertices(); ++i)
              for (int k = 0; k < 3; ++k) w(i, k) = mesh.V(i, k);
            return out;
          },
          "(n, 3) float64, m: the welded vertices (a copy).")
      .def_property_readonly(
          "faces",
          [](const Mesh& self) {
            const auto& mesh = self.loaded.mesh;
            py::array_t<std::int64_t> out({static_cast<py::ssize_t>(mesh.num_faces()), py::ssize_t{3}});
            auto w = out.mutable_unchecked<2>();
            for (Eigen::Index f = 0; f < mesh.num_faces(); ++f)
              for (int k = 0; k < 3; ++k) w(f, k) = mesh.F(f, k);
            return out;
          },
          "(m, 3) int64: the faces after welding and dropping degenerate ones (a copy).")
      .def_readonly("name", &Mesh::file, "The file path as given, or the in-memory mesh's name.")
      .def_readonly("units_scale", &Mesh::units_scale, "Metres per file unit the file was read with.")
      .def(
          "report",
          [](const Mesh& self) {
            grasp::geometry::TriangleMesh oriented = self.loaded.mesh;  // as grasp-inspect reports it
            const grasp::geometry::MeshReport report = grasp::geometry::OrientAndValidate(&oriented);
            return ToPython(grasp::io::MeshReportToJson(self.file, self.units_scale, self.loaded.report, report));
          },
          "The mesh report as a dict: the `grasp-inspect --json` object (docs/mesh-report.md).")
      .def("__repr__", [](const Mesh& self) {
        return "<grasp_planner.Mesh '" + self.file + "': " + std::to_string(self.loaded.mesh.num_vertices()) +
               " vertices, " + std::to_string(self.loaded.mesh.num_faces()) + " faces>";
      });

  m.def(
      "load_mesh",
      [](const std::string& path, const std::string& units, std::optional<double> scale, bool isolated) {
        grasp::geometry::MeshLoadOptions options;
        options.scale_to_m = grasp::geometry::MetresPer(grasp::geometry::ParseLengthUnit(units));
        if (scale) options.scale_to_m = *scale;
        auto mesh = std::make_shared<Mesh>();
        mesh->file = path;
        mesh->units_scale = options.scale_to_m;
        const py::gil_scoped_release release;
        mesh->loaded = isolated ? grasp::io::LoadMeshIsolated(path, options) : grasp::geometry::LoadMesh(path, options);
        return mesh;
      },
      py::arg("path"), py::kw_only(), py::arg("units") = "m", py::arg("scale") = py::none(),
      py::arg("isolated") = true, R"doc(
Loads a mesh file with assimp (any format it reads: OBJ, STL, PLY, glTF, ...).

units: "m", "cm", "mm" or "in", the file's length unit; scale: metres per file unit
(overrides units). isolated=True imports in a child process, as grasp-plan does, so that
a malformed file that crashes assimp raises ValueError instead of ending Python; False
imports in this process (faster for trusted files). Raises ValueError naming the file.)doc");

  // Table first, so that the Hand's signatures name it.
  py::class_<grasp::planner::TablePlane>(m, "Table", R"doc(
A table the hand must stay above: the solid half-space normal · x ≤ offset (object frame).

Table(offset, normal=(0, 0, 1))
    offset: m, along the unit up direction `normal` (normalised here), as grasp-plan's
    --table OFFSET --table-normal X Y Z.)doc")
      .def(py::init(&MakeTable), py::arg("offset"), py::arg("normal") = std::vector<double>{0, 0, 1})
      .def_property_readonly("normal", [](const grasp::planner::TablePlane& t) {
        return std::vector<double>(t.nhat.data(), t.nhat.data() + 3);
      })
      .def_readonly("offset", &grasp::planner::TablePlane::offset)
      .def("__repr__", [](const grasp::planner::TablePlane& t) {
        return "<grasp_planner.Table offset " + std::to_string(t.offset) + " m>";
      });

  py::class_<HandModel>(m, "Hand", R"doc(
A hand: the ideal-fingertips model built from keyword arguments, or a hand file
(Hand.from_file) that may name a URDF hand (docs/hands.md). Immutable; lengths in m,
stiffness in N/m, forces in N.

Hand(fingers=3, tip_radius=0.01, tip_curvature=None, stiffness=(1000, 1000, 1000),
     grip_force=5.0, max_grip_force=None, link_radius=None, link_length=0.1,
     max_span=0.25, min_spacing=None, friction=None, table=None)
    tip_curvature: κ_f (1/m), default 1 / tip_radius; negative for a cup.
    stiffness: [k_n, k_1, k_2] of every contact spring.
    max_grip_force: the most one fingertip presses with (N), default 4 grip forces.
    link_radius / min_spacing: default 0.7 / 2.2 tip radii.
    friction: Coulomb μ; with it plans also have frictional grasps.
    table: a Table the hand stays above.
Raises ValueError naming the field ("hand.fingers = 7: must be 2 to 5").)doc")
      .def(py::init([](int fingers, double tip_radius, std::optional<double> tip_curvature, const py::object& stiffness,
                       double grip_force, std::optional<double> max_grip_force, std::optional<double> link_radius,
                       double link_length, double max_span,
                       std::optional<double> min_spacing, std::optional<double> friction,
                       std::optional<grasp::planner::TablePlane> table) {
             HandModel hand;
             hand.fingers = fingers;
             hand.tip_radius = tip_radius;
             hand.tip_curvature = tip_curvature;
             hand.stiffness = ToVector3(stiffness, "hand.stiffness");
             hand.grip_force = grip_force;
             hand.max_grip_force = max_grip_force;
             hand.link_radius = link_radius;
             hand.link_length = link_length;
             hand.max_span = max_span;
             hand.min_spacing = min_spacing;
             hand.friction = friction;
             hand.table = table;
             grasp::planner::ValidateHand(hand);
             return hand;
           }),
           py::kw_only(), py::arg("fingers") = HandModel{}.fingers, py::arg("tip_radius") = HandModel{}.tip_radius,
           py::arg("tip_curvature") = py::none(),
           py::arg("stiffness") = std::vector<double>{HandModel{}.stiffness[0], HandModel{}.stiffness[1],
                                                      HandModel{}.stiffness[2]},
           py::arg("grip_force") = HandModel{}.grip_force, py::arg("max_grip_force") = py::none(),
           py::arg("link_radius") = py::none(),
           py::arg("link_length") = HandModel{}.link_length, py::arg("max_span") = HandModel{}.max_span,
           py::arg("min_spacing") = py::none(), py::arg("friction") = py::none(), py::arg("table") = py::none())
      .def_static(
          "from_file",
          [](const std::string& path, std::optional<double> friction, const py::object& stiffness,
             std::optional<double> grip_force, std::optional<double> max_grip_force,
             std::optional<grasp::planner::TablePlane> table) {
            // The fields grasp-plan's flags may change on a hand file, a URDF hand's too.
            HandModel hand = grasp::io::ParseHandJson(grasp::io::ReadTextFile(path), path, {}, /*validate=*/false);
            if (friction) hand.friction = *friction;
            if (!stiffness.is_none()) hand.stiffness = ToVector3(stiffness, "hand.stiffness");
            if (grip_force) hand.grip_force = *grip_force;
            if (max_grip_force) hand.max_grip_force = *max_grip_force;
            if (table) hand.table = *table;
            try {
              grasp::planner::ValidateHand(hand);
            } catch (const std::invalid_argument& e) {
              throw std::invalid_argument(path + ": " + e.what());
            }
            return hand;
          },
          py::arg("path"), py::kw_only(), py::arg("friction") = py::none(), py::arg("stiffness") = py::none(),
          py::arg("grip_force") = py::none(), py::arg("max_grip_force") = py::none(), py::arg("table") = py::none(),
          "Reads a hand file (docs/grasp-plan.md; with a `urdf` field a real hand, docs/hands.md), with "
          "friction (μ), stiffness [k_n, k_1, k_2] (N/m), grip_force (N), max_grip_force (N) and table in place "
          "of the file's when given (grasp-plan's --friction, --stiffness, --force, --max-grip-force, --table). "
          "Raises ValueError naming the file and field.")
      .def(
          "with_table",
          [](const HandModel& self, std::optional<grasp::planner::TablePlane> table) {
            HandModel hand = self;
            hand.table = table;
            return hand;
          },
          py::arg("table"), "A copy of this hand with another table (or None for none).")
      .def_readonly("fingers", &HandModel::fingers)
      .def_readonly("tip_radius", &HandModel::tip_radius, "m")
      .def_property_readonly("tip_curvature", &HandModel::fingertip_curvature, "κ_f in force (1/m)")
      .def_property_readonly("stiffness", [](const HandModel& h) { return std::vector<double>(h.stiffness.data(), h.stiffness.data() + 3); },
                             "[k_n, k_1, k_2] (N/m)")
      .def_readonly("grip_force", &HandModel::grip_force, "N")
      .def_property_readonly(
          "max_grip_force",
          [](const HandModel& h) -> std::optional<double> {
            return std::isfinite(h.finger_force_limit()) ? std::optional<double>(h.finger_force_limit()) : std::nullopt;
          },
          "the largest normal force of one fingertip in force (N), or None (a URDF hand bounded by its efforts)")
      .def_property_readonly("link_radius", &HandModel::finger_link_radius, "m")
      .def_readonly("link_length", &HandModel::link_length, "m")
      .def_readonly("max_span", &HandModel::max_span, "m")
      .def_property_readonly("min_spacing", &HandModel::min_tip_spacing, "m")
      .def_readonly("friction", &HandModel::friction, "μ, or None")
      .def_readonly("table", &HandModel::table, "the Table, or None")
      .def_property_readonly("is_articulated", [](const HandModel& h) { return h.articulated != nullptr; },
                             "True for a URDF hand: its grasps carry a palm pose and joint positions.")
      .def("to_dict", [](const HandModel& h) { return ToPython(grasp::io::HandToJson(h)); },
           "The plan JSON's `hand` object.")
      .def("__repr__", [](const HandModel& h) {
        return std::string("<grasp_planner.Hand ") + (h.articulated ? "URDF, " : "ideal fingertips, ") +
               std::to_string(h.fingers) + " fingers, tip radius " + std::to_string(h.tip_radius) + " m>";
      });

  py::class_<Object>(m, "Object", R"doc(
An object prepared once for many plans (planner::ObjectModel): the oriented, validated
mesh, its curvature tools and its FCL collision model. Plans on it skip the preparation
(the costly part of a first plan) and may use different hands, requests and tables.

Object(mesh, tip_radius=0.01)
    tip_radius: the smallest fingertip radius it will be planned with (m): a coarser mesh
    is split flat until its mean edge is below it. A plan from a Mesh uses the hand's,
    which gives the same grasps as an Object made with that radius.)doc")
      .def(py::init([](std::shared_ptr<Mesh> mesh, double tip_radius) {
             grasp::planner::ObjectOptions options;
             options.max_mean_edge = Finite(tip_radius, "tip_radius");
             const py::gil_scoped_release release;
             return Object{mesh, std::make_shared<const grasp::planner::ObjectModel>(mesh->loaded.mesh, options)};
           }),
           py::arg("mesh"), py::arg("tip_radius") = grasp::planner::ObjectOptions{}.max_mean_edge)
      .def_readonly("mesh", &Object::mesh)
      .def_property_readonly("reference_point",
                             [](const Object& o) {
                               const Eigen::Vector3d& p = o.model->reference_point();
                               return std::vector<double>(p.data(), p.data() + 3);
                             },
                             "The point the stiffness is taken about (m): the volume centroid, or the area "
                             "centroid of an open mesh.")
      .def_property_readonly("prepare_seconds", [](const Object& o) { return o.model->prepare_seconds(); });

  py::class_<Document>(m, "Document", "A JSON document of the library's schemas (plan, analysis).")
      .def("to_dict", [](const Document& d) { return ToPython(d.json); })
      .def("to_json", [](const Document& d) { return d.json.dump(2) + "\n"; },
           "The text grasp-plan -o writes (2-space indent, a final newline).")
      .def("save",
           [](const Document& d, const std::string& path) {
             grasp::io::CheckOutputPath(path);
             grasp::io::WriteFileAtomically(path, d.json.dump(2) + "\n");
           },
           py::arg("path"), "Writes to_json() to `path` atomically.");

  m.def(
      "plan_document",
      [](const py::object& target, const HandModel& hand, int top, int candidates,
         std::optional<double> min_separation, std::uint64_t seed, int threads, double time_limit,
         double site_spacing, int target_sites, double max_normal_tilt_deg, double penetration_tolerance,
         double min_force_share, std::optional<grasp::planner::TablePlane> table, std::optional<double> mass,
         std::optional<double> density, const py::object& gravity, int robust_samples, double robust_position_sigma,
         double robust_normal_sigma_deg, double robust_curvature_sigma, double robust_friction_sigma) {
        const grasp::planner::RobustnessSettings robustness{robust_samples, robust_position_sigma,
                                                            robust_normal_sigma_deg, robust_curvature_sigma,
                                                            robust_friction_sigma};
        return Plan(target, hand,
                    MakeRequest(top, candidates, min_separation, seed, threads, time_limit, site_spacing, target_sites,
                                max_normal_tilt_deg, penetration_tolerance, min_force_share, mass, density, gravity,
                                robustness),
                    table);
      },
      py::arg("target"), py::arg("hand"), py::kw_only(), py::arg("top") = grasp::planner::GraspPlanRequest{}.top_k,
      py::arg("candidates") = grasp::planner::GraspPlanRequest{}.max_candidates,
      py::arg("min_separation") = py::none(), py::arg("seed") = grasp::planner::GraspPlanRequest{}.seed,
      py::arg("threads") = 0, py::arg("time_limit") = 0.0,
      py::arg("site_spacing") = grasp::planner::GraspPlanRequest{}.site_spacing,
      py::arg("target_sites") = grasp::planner::GraspPlanRequest{}.target_sites,
      py::arg("max_normal_tilt_deg") = grasp::planner::GraspPlanRequest{}.max_normal_tilt_deg,
      py::arg("penetration_tolerance") = grasp::planner::GraspPlanRequest{}.penetration_tolerance,
      py::arg("min_force_share") = grasp::planner::GraspPlanRequest{}.min_force_share,
      py::arg("table") = py::none(), py::arg("mass") = py::none(), py::arg("density") = py::none(),
      py::arg("gravity") = py::none(),
      py::arg("robust_samples") = grasp::planner::RobustnessSettings{}.samples,
      py::arg("robust_position_sigma") = grasp::planner::RobustnessSettings{}.position_sigma,
      py::arg("robust_normal_sigma_deg") = grasp::planner::RobustnessSettings{}.normal_sigma_deg,
      py::arg("robust_curvature_sigma") = grasp::planner::RobustnessSettings{}.curvature_sigma,
      py::arg("robust_friction_sigma") = grasp::planner::RobustnessSettings{}.friction_sigma,
      "PlanGrasps() without the GIL, stopped by Ctrl-C (KeyboardInterrupt); the plan JSON of grasp-plan as a "
      "Document.");

  m.def(
      "plan_seconds",
      [](const Object& object, const HandModel& hand, int top, std::uint64_t seed, int threads) {
        grasp::planner::GraspPlanRequest request;
        request.top_k = top;
        request.seed = seed;
        request.threads = threads;
        const py::gil_scoped_release release;
        const auto start = std::chrono::steady_clock::now();
        const grasp::planner::GraspPlanResult result = grasp::planner::PlanGrasps(*object.model, hand, request);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (result.grasps.empty() && result.frictional_grasps.empty())
          throw std::runtime_error("plan_seconds: the plan found no grasp; time a mesh that has some");
        return seconds;
      },
      py::arg("object"), py::arg("hand"), py::kw_only(), py::arg("top") = 10, py::arg("seed") = 1,
      py::arg("threads") = 0,
      "Wall seconds of the bare C++ PlanGrasps() on a prepared object, for the overhead benchmark "
      "(bench/python_overhead.py).");

  m.def(
      "plan_from_json",
      [](const std::string& text, const std::string& source) {
        nlohmann::json j = grasp::io::ParsePlanJson(text, source);
        return Document{std::move(j)};
      },
      py::arg("text"), py::arg("source") = "plan JSON", "A plan JSON (grasp-plan's) as a Document.");

  m.def(
      "analyze_grasp_document",
      [](const std::string& grasp_file_text, const std::string& source, bool grip_force_range) {
        const grasp::io::GraspInput grasp = grasp::io::ParseGraspJson(grasp_file_text, source);
        grasp::stability::GraspAnalysisOptions options = grasp::io::AnalysisOptionsOf(grasp);
        options.analyze_grip_force = grip_force_range;
        grasp::stability::GraspAnalysis analysis;
        {
          const py::gil_scoped_release release;
          analysis = grasp::stability::AnalyzeGrasp(grasp.contacts, grasp.reference_point, options);
        }
        if (!grasp.reference_point_given)
          analysis.warnings.insert(analysis.warnings.begin(), grasp::io::NoReferencePointWarning(source));
        return Document{grasp::io::AnalysisToJson(analysis)};
      },
      py::arg("grasp_file_text"), py::arg("source"), py::arg("grip_force_range") = true,
      "grasp-stability --json on a grasp file's text (docs/grasp-format.md), as a Document.");
}
