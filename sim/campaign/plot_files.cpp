#include "sim/campaign/plot_files.hpp"

#include "analysis/kpi/plot.hpp"

namespace fl::sim::campaign {

namespace fs = std::filesystem;

std::string plot_stem(const std::vector<std::string>& parts, std::set<std::string>& used) {
  std::string stem;
  for (const auto& p : parts) {
    if (!stem.empty()) stem += '-';
    for (const char c : p) {
      const bool keep =
          (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
      stem += keep ? c : '_';
    }
  }
  std::string out = stem;
  for (int k = 2; !used.insert(out).second; ++k) out = stem + "-" + std::to_string(k);
  return out;
}

std::vector<fs::path> render_images(const std::string& body, const fs::path& dir, const std::string& stem,
                                    const std::vector<kpi::ImageFormat>& formats, int width, int height) {
  std::vector<fs::path> out;
  for (const auto format : formats) {
    const fs::path image = dir / (stem + "." + kpi::format_name(format));
    const std::string script = "# flowlayer campaign report\n" + kpi::script_head(format, width, height) + body;
    out.push_back(kpi::render_script(script, image).png);
  }
  return out;
}

}  // namespace fl::sim::campaign
