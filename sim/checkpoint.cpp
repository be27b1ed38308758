#include "sim/checkpoint.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/state_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace fl::sim {

namespace {
constexpr const char* kFormat = "flowlayer-state";
constexpr const char* kProgress = "progress_";

io::StateFile::F64Array vec3s(const std::vector<dem::Vec3>& v) {
  io::StateFile::F64Array a{std::vector<double>(3 * v.size()), 3};
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) a.data[3 * i + static_cast<std::size_t>(k)] = v[i][k];
  return a;
}
std::vector<dem::Vec3> to_vec3s(const std::vector<double>& d) {
  std::vector<dem::Vec3> v(d.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = dem::Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return v;
}
void put_contact(std::vector<double>& out, const dem::ContactState& s) {
  for (int k = 0; k < 3; ++k) out.push_back(s.shear[k]);
  for (int k = 0; k < 3; ++k) out.push_back(s.roll_torque[k]);
}
// A stored 64-bit integer that must fit [lo, hi] (a narrower type, a count): out of range is
// refused naming the field and value instead of wrapping round.
std::int64_t in_range(std::int64_t v, const std::string& file, const std::string& field, std::int64_t lo,
                      std::int64_t hi = std::numeric_limits<std::int64_t>::max()) {
  if (v < lo || v > hi)
    throw InputError(file, 0, field, fmt::format("must lie in [{}, {}]", lo, hi), std::to_string(v));
  return v;
}
template <class T>
std::vector<T> narrowed(const std::vector<std::int64_t>& v, const std::string& file, const std::string& field) {
  // T's largest value, or int64's where T's is larger (std::uint64_t: not -1)
  constexpr auto kHi = static_cast<std::int64_t>(
      std::min<std::uint64_t>(static_cast<std::uint64_t>(std::numeric_limits<T>::max()),
                              static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())));
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    out[k] = static_cast<T>(in_range(v[k], file, fmt::format("{}[{}]", field, k), 0, kHi));
  return out;
}
dem::ContactState get_contact(const std::vector<double>& d, std::size_t row) {
  dem::ContactState s;
  s.shear = dem::Vec3(d[6 * row], d[6 * row + 1], d[6 * row + 2]);
  s.roll_torque = dem::Vec3(d[6 * row + 3], d[6 * row + 4], d[6 * row + 5]);
  return s;
}
std::string stored_frame_fields(const FrameFields& fields) {
  const std::string list = to_string(fields);
  return list.empty() ? "none" : list;
}
FrameFields loaded_frame_fields(const std::string& text, const std::string& file) {
  for (const FrameFields fields :
       {FrameFields{false, false}, FrameFields{true, false}, FrameFields{false, true}, FrameFields{true, true}})
    if (stored_frame_fields(fields) == text) return fields;
  throw InputError(file, 0, "/frame_fields", "must be none, force, contacts or force,contacts", text);
}
}  // namespace

std::string new_run_id() {
  std::random_device rd;
  std::string id;
  for (int k = 0; k < 4; ++k) id += fmt::format("{:08x}", static_cast<std::uint32_t>(rd()));
  return id;
}

void save_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  const dem::SystemState& s = c.system;
  io::StateFile f;
  f.format = kFormat;
  f.version = 1;
  f.text["kind"] = c.kind;
  f.text["setup_kind"] = std::string(to_string(c.setup_kind));
  f.text["setup_toml"] = c.setup_toml;
  if (!c.run_id.empty()) f.text["run_id"] = c.run_id;
  f.f64["time"] = s.time;
  f.f64["dt"] = s.dt;
  f.i64["step"] = s.step;
  f.i64["next_id"] = s.next_id;
  f.i64["neighbour_builds"] = static_cast<std::int64_t>(s.neighbour_builds);
  f.i64["has_forces"] = s.has_forces ? 1 : 0;
  f.i64["frames_written"] = c.frames_written;
  f.f64["next_frame"] = c.next_frame;
  f.f64["next_checkpoint"] = c.next_checkpoint;
  f.f64["frame_interval"] = c.frame_interval;
  f.f64["checkpoint_every"] = c.checkpoint_every;
  f.provenance = c.provenance;
  if (c.frame_fields) f.text["frame_fields"] = stored_frame_fields(*c.frame_fields);
  for (const auto& [name, value] : c.setup_progress) f.f64[kProgress + name] = value;
  f.i64_arrays["id"] = {s.particles.id, 1};
  f.f64_arrays["position"] = vec3s(s.particles.position);
  f.f64_arrays["velocity"] = vec3s(s.particles.velocity);
  f.f64_arrays["angular_velocity"] = vec3s(s.particles.angular_velocity);
  f.f64_arrays["radius"] = {s.particles.radius, 1};
  f.f64_arrays["mass"] = {s.particles.mass, 1};
  f.f64_arrays["inertia"] = {s.particles.inertia, 1};
  f.i64_arrays["material"] = {std::vector<std::int64_t>(s.particles.material.begin(), s.particles.material.end()), 1};
  if (s.has_forces) {
    f.f64_arrays["force"] = vec3s(s.particles.force);
    f.f64_arrays["torque"] = vec3s(s.particles.torque);
  }
  if (!s.build_position.empty()) f.f64_arrays["build_position"] = vec3s(s.build_position);
  io::StateFile::I64Array pair_ids{{}, 2}, wall_ids{{}, 3};
  io::StateFile::F64Array pair_state{{}, 6}, wall_state{{}, 6};
  for (const auto& p : s.pairs) {
    pair_ids.data.push_back(p.id_a);
    pair_ids.data.push_back(p.id_b);
    put_contact(pair_state.data, p.state);
  }
  for (const auto& w : s.walls) {
    wall_ids.data.push_back(w.id);
    wall_ids.data.push_back(w.wall);
    wall_ids.data.push_back(w.slot);
    put_contact(wall_state.data, w.state);
  }
  f.i64_arrays["pair_ids"] = std::move(pair_ids);
  f.f64_arrays["pair_state"] = std::move(pair_state);
  f.i64_arrays["wall_ids"] = std::move(wall_ids);
  f.f64_arrays["wall_state"] = std::move(wall_state);
  if (c.factory) {
    const dem::FactoryState& fs = *c.factory;
    f.text["factory_rng"] = fs.rng;
    f.f64_arrays["factory_class_mass"] = {fs.class_mass, 1};
    f.i64_arrays["factory_class_count"] = {std::vector<std::int64_t>(fs.class_count.begin(), fs.class_count.end()), 1};
    f.f64["factory_inserted_mass"] = fs.inserted_mass;
    f.i64["factory_inserted_count"] = static_cast<std::int64_t>(fs.inserted_count);
    f.f64["factory_next_event"] = fs.next_event;
    f.i64["factory_done"] = fs.done ? 1 : 0;
    f.i64["factory_backlog"] = static_cast<std::int64_t>(fs.backlog);
  }
  io::write_state_file(path, f);
}

Checkpoint load_checkpoint(const std::filesystem::path& path, const std::string& kind) {
  const io::StateFile f = io::read_state_file(path, kFormat);
  const std::string file = path.string();
  if (f.version != 1) throw InputError(file, 0, "/@version", "unsupported version", std::to_string(f.version));
  Checkpoint c;
  c.kind = f.get_text("kind");
  if (c.kind != "checkpoint" && c.kind != "bed") throw InputError(file, 0, "/kind", "is not checkpoint or bed", c.kind);
  if (!kind.empty() && c.kind != kind)
    throw InputError(file, 0, "/kind", "is a " + c.kind + " file, a " + kind + " file is needed here", c.kind);
  c.setup_kind = setup_kind_from_string(f.get_text("setup_kind"), file, 0, "/setup_kind");
  c.setup_toml = f.get_text("setup_toml");
  if (f.has("run_id")) c.run_id = f.get_text("run_id");
  c.provenance = f.provenance;
  if (f.has("frame_fields")) c.frame_fields = loaded_frame_fields(f.get_text("frame_fields"), file);
  dem::SystemState& s = c.system;
  s.time = f.get_f64("time");
  s.dt = f.get_f64("dt");
  if (!(std::isfinite(s.time) && s.time >= 0.0))
    throw InputError(file, 0, "/@time", "must be >= 0", std::to_string(s.time));
  if (!(std::isfinite(s.dt) && s.dt > 0.0)) throw InputError(file, 0, "/@dt", "must be > 0", std::to_string(s.dt));
  s.step = in_range(f.get_i64("step"), file, "/@step", 0);
  s.next_id = in_range(f.get_i64("next_id"), file, "/@next_id", 0);
  s.neighbour_builds =
      static_cast<std::uint64_t>(in_range(f.get_i64("neighbour_builds"), file, "/@neighbour_builds", 0));
  s.has_forces = f.get_i64("has_forces") != 0;
  c.frames_written = f.get_i64("frames_written");
  c.next_frame = f.get_f64("next_frame");
  c.next_checkpoint = f.get_f64("next_checkpoint");
  c.frame_interval = f.get_f64("frame_interval");
  c.checkpoint_every = f.get_f64("checkpoint_every");
  for (const auto& [name, value] : f.f64)
    if (name.rfind(kProgress, 0) == 0) c.setup_progress[name.substr(std::string(kProgress).size())] = value;
  s.particles.id = f.get_i64_array("id", 1);
  const std::size_t n = s.particles.id.size();
  s.particles.position = to_vec3s(f.get_f64_array("position", 3, n));
  s.particles.velocity = to_vec3s(f.get_f64_array("velocity", 3, n));
  s.particles.angular_velocity = to_vec3s(f.get_f64_array("angular_velocity", 3, n));
  s.particles.radius = f.get_f64_array("radius", 1, n);
  s.particles.mass = f.get_f64_array("mass", 1, n);
  s.particles.inertia = f.get_f64_array("inertia", 1, n);
  s.particles.material = narrowed<std::int32_t>(f.get_i64_array("material", 1, n), file, "/material");
  if (s.has_forces) {
    s.particles.force = to_vec3s(f.get_f64_array("force", 3, n));
    s.particles.torque = to_vec3s(f.get_f64_array("torque", 3, n));
  } else {
    s.particles.force.assign(n, dem::Vec3::Zero());
    s.particles.torque.assign(n, dem::Vec3::Zero());
  }
  if (f.has("build_position")) s.build_position = to_vec3s(f.get_f64_array("build_position", 3, n));
  const auto& pid = f.get_i64_array("pair_ids", 2);
  const std::size_t np = pid.size() / 2;
  const auto& pst = f.get_f64_array("pair_state", 6, np);
  for (std::size_t k = 0; k < np; ++k) s.pairs.push_back({pid[2 * k], pid[2 * k + 1], get_contact(pst, k)});
  const auto& wid = f.get_i64_array("wall_ids", 3);
  const std::size_t nw = wid.size() / 3;
  const auto& wst = f.get_f64_array("wall_state", 6, nw);
  constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();
  for (std::size_t k = 0; k < nw; ++k) {  // rows of (particle id, wall index, slot)
    const auto at = [k](const char* col) { return fmt::format("/wall_ids[{}].{}", k, col); };
    const auto wall = static_cast<std::int32_t>(in_range(wid[3 * k + 1], file, at("wall"), 0, kInt32Max));
    const auto slot = static_cast<std::int32_t>(in_range(wid[3 * k + 2], file, at("slot"), 0, kInt32Max));
    s.walls.push_back({wid[3 * k], wall, slot, get_contact(wst, k)});
  }
  if (f.has("factory_rng")) {
    dem::FactoryState fs;
    fs.rng = f.get_text("factory_rng");
    fs.class_mass = f.get_f64_array("factory_class_mass", 1);
    fs.class_count = narrowed<std::uint64_t>(f.get_i64_array("factory_class_count", 1, fs.class_mass.size()), file,
                                             "/factory_class_count");
    fs.inserted_mass = f.get_f64("factory_inserted_mass");
    fs.inserted_count =
        static_cast<std::uint64_t>(in_range(f.get_i64("factory_inserted_count"), file, "/@factory_inserted_count", 0));
    fs.next_event = f.get_f64("factory_next_event");
    fs.done = f.get_i64("factory_done") != 0;
    fs.backlog = static_cast<std::uint64_t>(in_range(f.get_i64("factory_backlog"), file, "/@factory_backlog", 0));
    c.factory = fs;
  }
  return c;
}

}  // namespace fl::sim
