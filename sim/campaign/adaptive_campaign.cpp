// flowlayer campaign — the directory side of an adaptive design (see adaptive_campaign.hpp).
#include "sim/campaign/adaptive_campaign.hpp"

#include "analysis/io/error.hpp"
#include "sim/campaign/runner.hpp"
#include "sim/campaign/task.hpp"

#include <algorithm>

namespace fl::sim::campaign {

namespace fs = std::filesystem;

std::vector<DesignPoint> prepared_points(const fs::path& dir) {
  std::vector<DesignPoint> out;
  if (!fs::exists(dir / "ids.txt")) return out;
  for (const std::string& id : run_ids(dir)) {
    const Task t = read_task(dir / "runs" / id);
    if (std::find(out.begin(), out.end(), t.factors) == out.end()) out.push_back(t.factors);
  }
  return out;
}

std::vector<Record> directory_records(const fs::path& dir) {
  std::vector<Record> out;
  for (const std::string& id : run_ids(dir))
    if (auto r = read_record(dir / "runs" / id)) out.push_back(std::move(*r));
  return out;
}

std::vector<Target> adaptive_targets(const Campaign& c, const fs::path& dir, const std::vector<Record>& records) {
  const std::vector<std::string>& kpis = c.design.adaptive.kpis;
  std::vector<Target> out;
  for (Target& t : targets_from(dir, records, {c.design.adaptive.measured_path}))
    if (std::find(kpis.begin(), kpis.end(), t.kpi) != kpis.end()) out.push_back(std::move(t));
  return out;
}

Campaign with_prepared_points(Campaign c, const fs::path& dir) {
  const std::vector<DesignPoint> held = prepared_points(dir);
  if (held.size() <= c.points.size()) return c;
  if (!std::equal(c.points.begin(), c.points.end(), held.begin()))
    throw InputError(dir.string(), 0, "--dir", "holds another campaign's points: use another --dir");
  c.points = held;
  return c;
}

}  // namespace fl::sim::campaign
