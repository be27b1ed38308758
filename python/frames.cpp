// flowlayer Python module — Frame (numpy views of its fields), SetupMeta, the frame made from
// the caller's arrays, and the readers of run files, LIGGGHTS/LAMMPS dumps and EDEM CSV
// (io::open_frames with the CLI's reader options).
#include "python/frames.hpp"

#include "analysis/frame_stats.hpp"
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "python/bindings.hpp"
#include "python/numpy_util.hpp"
#include "python/options.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

namespace fl::python {

namespace fa = fl::analysis;

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

bool is_path(const py::handle& obj) { return py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__"); }

std::string path_text(const py::handle& obj) {
  return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
}

std::string shape_text(const py::array& a) { return py::str(a.attr("shape")).cast<std::string>(); }

/// The rows of an (N, 3) array, or an InputError naming the argument.
void check_rows3(const DoubleArray& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw InputError("arrays", 0, name, "must have shape (N, 3)", shape_text(a));
}

void copy_rows3(const DoubleArray& a, fa::RowMatX3& m) {
  const auto n = static_cast<Eigen::Index>(a.shape(0));
  m = Eigen::Map<const fa::RowMatX3>(a.data(), n, 3);
}

Eigen::VectorXd vector_of(const DoubleArray& a, const char* name, py::ssize_t n) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw InputError("arrays", 0, name, "must have shape (" + std::to_string(n) + ",)", shape_text(a));
  return Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(n));
}

/// A frame of the caller's arrays (copied once into the frame); validated like a reader's frame.
fa::Frame frame_from_arrays(
    const DoubleArray& positions, const DoubleArray& velocities, const std::optional<DoubleArray>& radii,
    const std::optional<DoubleArray>& diameters,
    const std::optional<py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>>& ids, double time,
    const std::optional<DoubleArray>& masses, std::optional<double> density,
    const std::optional<DoubleArray>& angular_velocities, const std::optional<fa::SetupMeta>& setup,
    std::int64_t step) {
  check_rows3(positions, "positions");
  check_rows3(velocities, "velocities");
  const py::ssize_t n = positions.shape(0);
  if (radii.has_value() == diameters.has_value())
    throw InputError("arrays", 0, "radii/diameters", "give exactly one of radii and diameters");
  fa::Frame f;
  f.time = time;
  f.step = step;
  copy_rows3(positions, f.position);
  copy_rows3(velocities, f.velocity);
  f.diameter = radii ? Eigen::VectorXd(2.0 * vector_of(*radii, "radii", n)) : vector_of(*diameters, "diameters", n);
  if (ids) {
    if (ids->ndim() != 1 || ids->shape(0) != n)
      throw InputError("arrays", 0, "ids", "must have shape (" + std::to_string(n) + ",)");
    f.id.assign(ids->data(), ids->data() + n);
  } else {
    for (py::ssize_t i = 0; i < n; ++i) f.id.push_back(i);
  }
  if (masses) {
    f.mass = vector_of(*masses, "masses", n);
  } else if (density) {
    if (!(*density > 0.0)) throw InputError("arrays", 0, "density", "must be > 0", std::to_string(*density));
    f.mass = *density * std::numbers::pi / 6.0 * f.diameter.array().cube();
  } else {
    throw InputError("arrays", 0, "masses", "give masses or density (mass = density * pi d^3 / 6)");
  }
  if (angular_velocities) {
    check_rows3(*angular_velocities, "angular_velocities");
    f.angular_velocity.emplace();
    copy_rows3(*angular_velocities, *f.angular_velocity);
  }
  if (setup) f.setup = *setup;
  f.validate("arrays");
  return f;
}

py::object field3(const py::object& self, fa::RowMatX3 fa::Frame::*field) {
  const fa::RowMatX3& m = self.cast<fa::Frame&>().*field;
  return view_of(m.data(), m.rows(), 3, self);
}

py::object field1(const py::object& self, Eigen::VectorXd fa::Frame::*field) {
  const Eigen::VectorXd& v = self.cast<fa::Frame&>().*field;
  return view_of(v.data(), v.size(), 0, self);
}

/// Streams frames one at a time; each frame it yields owns its arrays.
class Reader {
 public:
  Reader(std::unique_ptr<io::FrameReader> r) : r_(std::move(r)) {}
  fa::Frame next() {
    fa::Frame f;
    bool more = false;
    {
      py::gil_scoped_release free;
      more = r_->next(f);
    }
    if (!more) throw py::stop_iteration();
    return f;
  }
  [[nodiscard]] long frame_count() const { return r_->frame_count(); }
  [[nodiscard]] std::string path() const { return r_->path().string(); }
  io::FrameReader& raw() { return *r_; }

 private:
  std::unique_ptr<io::FrameReader> r_;
};

Reader open_reader(const std::filesystem::path& path, const py::kwargs& kw) {
  const tools::Common o = common_options(kw, "open_frames", OptionGroups{.reader = true});
  return Reader(io::open_frames(path, tools::read_options(o)));
}

void bind_setup_meta(py::module_& m) {
  py::class_<fa::SetupMeta>(m, "SetupMeta", "The setup metadata Algorithm 1's filters need (analysis/frame.hpp)")
      .def(py::init([](std::string kind, double drum_radius, double cx, double cz, int axis, double ledge_position,
                       int sign, double gravity) {
             fa::SetupMeta s;
             s.kind = std::move(kind);
             s.drum_radius = drum_radius;
             s.drum_center_x = cx;
             s.drum_center_z = cz;
             s.ledge_axis = axis;
             s.ledge_position = ledge_position;
             s.ledge_sign = sign;
             s.gravity = gravity;
             return s;
           }),
           py::kw_only(), py::arg("kind") = "generic", py::arg("drum_radius") = 0.0, py::arg("drum_center_x") = 0.0,
           py::arg("drum_center_z") = 0.0, py::arg("ledge_axis") = 1, py::arg("ledge_position") = 0.0,
           py::arg("ledge_sign") = 1, py::arg("gravity") = 9.81)
      .def_readwrite("kind", &fa::SetupMeta::kind)
      .def_readwrite("drum_radius", &fa::SetupMeta::drum_radius)
      .def_readwrite("drum_center_x", &fa::SetupMeta::drum_center_x)
      .def_readwrite("drum_center_z", &fa::SetupMeta::drum_center_z)
      .def_readwrite("ledge_axis", &fa::SetupMeta::ledge_axis)
      .def_readwrite("ledge_position", &fa::SetupMeta::ledge_position)
      .def_readwrite("ledge_sign", &fa::SetupMeta::ledge_sign)
      .def_readwrite("gravity", &fa::SetupMeta::gravity)
      .def_readwrite("setup_text", &fa::SetupMeta::setup_text)
      .def("__repr__", [](const fa::SetupMeta& s) {
        return "SetupMeta(kind='" + s.kind + "', drum_radius=" + std::to_string(s.drum_radius) + ")";
      });
}

void bind_frame(py::module_& m) {
  py::class_<fa::Frame>(m, "Frame",
                        "One snapshot. The array attributes are views of the frame's memory (no copy; the frame stays "
                        "alive while a view does); radii is computed (diameters / 2).")
      .def(py::init(&frame_from_arrays), py::arg("positions"), py::arg("velocities"), py::kw_only(),
           py::arg("radii") = py::none(), py::arg("diameters") = py::none(), py::arg("ids") = py::none(),
           py::arg("time") = 0.0, py::arg("masses") = py::none(), py::arg("density") = py::none(),
           py::arg("angular_velocities") = py::none(), py::arg("setup") = py::none(), py::arg("step") = -1)
      .def_readwrite("time", &fa::Frame::time)
      .def_readwrite("step", &fa::Frame::step)
      .def_property_readonly("ids",
                             [](const py::object& self) {
                               auto& f = self.cast<fa::Frame&>();
                               return py::array_t<std::int64_t>({static_cast<py::ssize_t>(f.id.size())},
                                                                {py::ssize_t{8}}, f.id.data(), self);
                             })
      .def_property_readonly("positions", [](const py::object& self) { return field3(self, &fa::Frame::position); })
      .def_property_readonly("velocities", [](const py::object& self) { return field3(self, &fa::Frame::velocity); })
      .def_property_readonly("angular_velocities",
                             [](const py::object& self) -> py::object {
                               auto& f = self.cast<fa::Frame&>();
                               if (!f.angular_velocity) return py::none();
                               return view_of(f.angular_velocity->data(), f.angular_velocity->rows(), 3, self);
                             })
      .def_property_readonly("diameters", [](const py::object& self) { return field1(self, &fa::Frame::diameter); })
      .def_property_readonly("masses", [](const py::object& self) { return field1(self, &fa::Frame::mass); })
      .def_property_readonly("radii",
                             [](const fa::Frame& f) {
                               std::vector<double> r(f.diameter.data(), f.diameter.data() + f.diameter.size());
                               for (double& x : r) x *= 0.5;
                               return move_to_numpy(std::move(r));
                             })
      .def_property_readonly("materials",
                             [](const py::object& self) {
                               auto& f = self.cast<fa::Frame&>();
                               return py::array_t<std::int32_t>({static_cast<py::ssize_t>(f.material.size())},
                                                                {py::ssize_t{4}}, f.material.data(), self);
                             })
      .def_property(
          "setup", [](fa::Frame& f) -> fa::SetupMeta& { return f.setup; },
          [](fa::Frame& f, const fa::SetupMeta& s) { f.setup = s; }, py::return_value_policy::reference_internal)
      .def("__len__", &fa::Frame::size)
      .def("__repr__", [](const fa::Frame& f) {
        return "Frame(time=" + std::to_string(f.time) + ", particles=" + std::to_string(f.size()) + ")";
      });
}

void bind_readers(py::module_& m) {
  py::class_<Reader>(m, "FrameReader", "Frames of one file, one at a time (iterate over it)")
      .def("__iter__", [](Reader& r) -> Reader& { return r; })
      .def("__next__", &Reader::next)
      .def_property_readonly("frame_count", &Reader::frame_count, "frames in the file, -1 when unknown")
      .def_property_readonly("path", &Reader::path);
  m.def("open_frames", &open_reader, py::arg("path"),
        "Open a run file, LIGGGHTS/LAMMPS dump or EDEM CSV; options: format, density, dt, length_scale");
  m.def(
      "read_frames",
      [](const std::filesystem::path& path, const py::kwargs& kw) {
        Reader r = open_reader(path, kw);
        py::list out;
        while (true) {
          try {
            out.append(r.next());
          } catch (const py::stop_iteration&) {
            break;
          }
        }
        if (out.empty()) throw InputError(path.string(), 0, "", "holds no frames");
        return out;
      },
      py::arg("path"), "Every frame of a file, as a list");
  m.def(
      "read_frame",
      [](const std::filesystem::path& path, std::optional<long> index, std::optional<double> time,
         const py::kwargs& kw) {
        if (index && time) throw py::value_error("read_frame: give index or time, not both");
        if (index && *index < 0) throw InputError(path.string(), 0, "index", "must be >= 0", std::to_string(*index));
        Reader r = open_reader(path, kw);
        py::gil_scoped_release free;
        return pick_frame(r.raw(), path.string(), index, time);
      },
      py::arg("path"), py::arg("index") = py::none(), py::arg("time") = py::none(),
      "One frame: by 0-based index (default 0) or the one nearest in time");
}

}  // namespace

fa::Frame pick_frame(io::FrameReader& r, const std::string& file, std::optional<long> index,
                     std::optional<double> time) {
  const long want = index.value_or(0);
  auto pick = time ? fa::FramePick::nearest(*time) : fa::FramePick::at_index(want);
  fa::Frame f;
  while (r.next(f) && pick.offer(f)) {
  }
  if (!pick.found()) {
    const long k = pick.seen();
    if (k == 0) throw InputError(file, 0, "", "holds no frames");
    throw InputError(file, 0, "index", "the file has only " + std::to_string(k) + " frames", std::to_string(want));
  }
  return std::move(pick.frame());
}

Source source_of(const py::handle& obj, const char* function) {
  Source s;
  const auto add = [&](const py::handle& item) {
    if (is_path(item)) {
      s.files.push_back(path_text(item));
    } else if (py::isinstance<fa::Frame>(item)) {
      s.frames.push_back(&item.cast<fa::Frame&>());
      s.keep.append(item);
    } else {
      throw py::type_error(std::string(function) + ": expected a file path, a Frame, or a sequence of them; got " +
                           py::str(py::type::of(item)).cast<std::string>());
    }
  };
  if (is_path(obj) || py::isinstance<fa::Frame>(obj)) {
    add(obj);
  } else if (py::isinstance<py::sequence>(obj)) {
    for (const auto& item : obj.cast<py::sequence>()) add(item);
    if (s.files.empty() && s.frames.empty()) throw py::value_error(std::string(function) + ": the sequence is empty");
  } else {
    add(obj);
  }
  if (!s.files.empty() && !s.frames.empty())
    throw py::type_error(std::string(function) + ": give file paths or Frames, not both");
  return s;
}

void bind_frames(py::module_& m) {
  bind_setup_meta(m);
  bind_frame(m);
  bind_readers(m);
}

}  // namespace fl::python
