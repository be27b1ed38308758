// `fake_incline campaign exec DIR ID`: what `flowlayer campaign exec` does for one run, with the
// straight lines of fake_incline.hpp in place of the DEM: reads the run's task, writes its record.
#include "fake_incline.hpp"

#include "sim/campaign/record.hpp"
#include "sim/campaign/task.hpp"
#include "sim/provenance.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 5 || std::string(argv[1]) != "campaign" || std::string(argv[2]) != "exec") {
    std::cerr << "usage: fake_incline campaign exec DIR ID\n";
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path run_dir = fs::path(argv[3]) / "runs" / argv[4];
  const fl::sim::campaign::Task task = fl::sim::campaign::read_task(run_dir);
  const toml::table setup = toml::parse(task.setup_toml);
  const double mu_w = setup.at_path("interactions.particle_steel.mu_s").value_or(-1.0);
  const double mu_p = setup.at_path("interactions.particle_particle.mu_s").value_or(-1.0);
  fl::sim::campaign::Record r = fl::sim::campaign::record_for(task);
  r.executions = 1;
  r.finished_utc = fl::sim::utc_now_iso8601();
  if (mu_w < fake_incline::kNoHeapBelow) {
    r.status = "failed";
    r.error = fake_incline::kNoHeap;
  } else {
    r.status = "done";
    for (const auto& [name, v] : fake_incline::kpis(mu_w, mu_p, task.seed))
      if (task.kpis.empty() || std::find(task.kpis.begin(), task.kpis.end(), name) != task.kpis.end()) r.kpis[name] = v;
  }
  fl::sim::campaign::write_record(run_dir, r);
  return r.status == "done" ? 0 : 1;
}
