#include "sim/campaign/record.hpp"

#include "sim/build_info.hpp"
#include "sim/campaign/json_file.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace fl::sim::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

Record record_for(const Task& t) {
  Record r;
  r.run_id = t.id;
  r.case_name = t.case_name;
  r.setup_hash = text_hash(t.setup_toml);
  r.factors = t.factors;
  r.seed = t.seed;
  r.provenance.version = std::string(build::version());
  r.provenance.commit = std::string(build::commit());
  r.provenance.native_build = build::native();
  r.provenance.compile_flags = std::string(build::compile_flags());
  r.provenance.avx2_kernel_flags = std::string(build::avx2_kernel_flags());
  r.provenance.compiler = std::string(build::compiler());
  return r;
}

namespace {

/// NaN (an undefined KPI) is written as null and read back as NaN.
json numbers(const std::map<std::string, double>& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[k] = std::isfinite(v) ? json(v) : json(nullptr);
  return j;
}

std::map<std::string, double> numbers(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key) || !j.at(key).is_object()) throw InputError(file, 0, key, "is missing or not an object");
  std::map<std::string, double> out;
  for (const auto& [k, v] : j.at(key).items()) {
    if (v.is_null()) {
      out[k] = std::numeric_limits<double>::quiet_NaN();
    } else if (v.is_number()) {
      out[k] = v.get<double>();
    } else {
      throw InputError(file, 0, std::string(key) + "." + k, "is not a number or null", v.dump());
    }
  }
  return out;
}

/// A key of the provenance added after the first records: its value, or `fallback` when absent.
template <class T>
T optional_get(const json& j, const char* key, const std::string& file, T fallback) {
  return j.contains(key) ? json_get<T>(j, key, file) : fallback;
}

json provenance_json(const io::Provenance& p) {
  return {{"command", p.command},
          {"flowlayer_version", p.version},
          {"flowlayer_commit", p.commit},
          {"threads", p.threads},
          {"simd_kernel", p.simd_kernel},
          {"simd_lanes", p.simd_lanes},
          {"native_build", p.native_build},
          {"compile_flags", p.compile_flags},
          {"avx2_kernel_flags", p.avx2_kernel_flags},
          {"compiler", p.compiler},
          {"dt", p.dt},
          {"host", p.host},
          {"started_utc", p.date_utc}};
}

io::Provenance read_provenance(const json& j, const std::string& f) {
  io::Provenance p;
  p.command = json_get<std::string>(j, "command", f);
  p.version = json_get<std::string>(j, "flowlayer_version", f);
  p.commit = json_get<std::string>(j, "flowlayer_commit", f);
  p.threads = json_get<int>(j, "threads", f);
  p.simd_kernel = optional_get<std::string>(j, "simd_kernel", f, "");
  p.simd_lanes = optional_get<int>(j, "simd_lanes", f, 0);
  p.native_build = optional_get<bool>(j, "native_build", f, false);
  p.compile_flags = optional_get<std::string>(j, "compile_flags", f, "");
  p.avx2_kernel_flags = optional_get<std::string>(j, "avx2_kernel_flags", f, "");
  p.compiler = optional_get<std::string>(j, "compiler", f, "");
  p.dt = optional_get<double>(j, "dt", f, 0.0);
  p.host = optional_get<std::string>(j, "host", f, "");
  p.date_utc = optional_get<std::string>(j, "started_utc", f, "");
  return p;
}

}  // namespace

void write_record(const fs::path& run_dir, const Record& r) {
  json j = {{"format", "flowlayer-campaign-record"},
            {"version", 1},
            {"run_id", r.run_id},
            {"case", r.case_name},
            {"setup_hash", r.setup_hash},
            {"factors", r.factors},
            {"seed", r.seed},
            {"status", r.status},
            {"error", r.error},
            {"wall_s", r.wall_s},
            {"executions", r.executions},
            {"simulated_s", r.simulated_s},
            {"kpis", numbers(r.kpis)},
            {"finished_utc", r.finished_utc}};
  j.update(provenance_json(r.provenance));
  write_text_atomic(run_dir / "record.json", j.dump(2) + "\n");
}

std::optional<Record> read_record(const fs::path& run_dir) {
  const fs::path file = run_dir / "record.json";
  if (!fs::exists(file)) return std::nullopt;
  const json j = read_json(file, "flowlayer-campaign-record");
  const std::string f = file.string();
  Record r;
  r.run_id = json_get<std::string>(j, "run_id", f);
  r.case_name = json_get<std::string>(j, "case", f);
  r.setup_hash = json_get<std::string>(j, "setup_hash", f);
  r.factors = json_get<std::map<std::string, double>>(j, "factors", f);
  r.seed = json_get<std::uint64_t>(j, "seed", f);
  r.provenance = read_provenance(j, f);
  r.status = json_get<std::string>(j, "status", f);
  r.error = json_get<std::string>(j, "error", f);
  r.wall_s = json_get<double>(j, "wall_s", f);
  r.executions = json_get<int>(j, "executions", f);
  r.simulated_s = json_get<double>(j, "simulated_s", f);
  r.kpis = numbers(j, "kpis", f);
  r.finished_utc = json_get<std::string>(j, "finished_utc", f);
  if (r.status != "done" && r.status != "failed") throw InputError(f, 0, "status", "is not done or failed", r.status);
  return r;
}

}  // namespace fl::sim::campaign
