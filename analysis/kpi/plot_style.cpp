#include "analysis/kpi/plot_style.hpp"

#include "analysis/io/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace fl::kpi {

const char* format_name(ImageFormat f) {
  switch (f) {
    case ImageFormat::Svg:
      return "svg";
    case ImageFormat::Pdf:
      return "pdf";
    case ImageFormat::Png:
      break;
  }
  return "png";
}

namespace {

std::optional<ImageFormat> format_named(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto f : {ImageFormat::Png, ImageFormat::Svg, ImageFormat::Pdf})
    if (s == format_name(f)) return f;
  return std::nullopt;
}

std::string terminal(ImageFormat format, int width, int height) {
  switch (format) {
    case ImageFormat::Svg:
      return fmt::format("set terminal svg size {},{} dynamic enhanced font 'Sans,11' background rgb 'white'\n", width,
                         height);
    case ImageFormat::Pdf:
      return fmt::format("set terminal pdfcairo size {:.4g}in,{:.4g}in enhanced font 'Sans,9'\n", width / 100.0,
                         height / 100.0);
    case ImageFormat::Png:
      break;
  }
  return fmt::format(
      "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {{\n"
      "  set terminal pngcairo size {0},{1} enhanced font 'Sans,11'\n"
      "}} else {{\n"
      "  set terminal png size {0},{1}\n"
      "}}\n",
      width, height);
}

}  // namespace

std::optional<ImageFormat> format_of_extension(const std::filesystem::path& image) {
  const std::string ext = image.extension().string();
  if (ext.size() < 2) return std::nullopt;
  return format_named(ext.substr(1));
}

ImageFormat parse_format(const std::string& value, const std::string& option) {
  if (const auto f = format_named(value)) return *f;
  throw InputError("command line", 0, option, "expected png, svg or pdf", value);
}

ImageFormat resolve_format(const std::optional<ImageFormat>& requested, const std::filesystem::path& image) {
  const auto by_ext = format_of_extension(image);
  if (requested && by_ext && *requested != *by_ext) {
    throw InputError(
        image.string(), 0, "--format",
        std::string("is ") + format_name(*requested) + " but the output's extension names " + format_name(*by_ext),
        format_name(*requested));
  }
  return requested.value_or(by_ext.value_or(ImageFormat::Png));
}

std::string script_head(ImageFormat format, int width, int height) {
  const char* ext = format_name(format);
  std::string upper = ext;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::string s = "# Self-contained: the data are in the datablocks below. Edit freely and re-run with\n";
  s += fmt::format("#   gnuplot THIS_FILE            (writes the {} named in 'outfile' below)\n", upper);
  s += fmt::format("#   gnuplot -e \"outfile='x.{}'\" THIS_FILE\n", ext);
  s += fmt::format("if (!exists(\"outfile\")) outfile = 'plot.{}'\n", ext);
  s += terminal(format, width, height);
  s += "set output outfile\n";
  s += "set datafile missing 'NaN'\n";
  s += "set grid\n";
  s += "# the shared style: viridis palette, line colours, border\n";
  s += "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n";
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  for (int k = 0; k < 8; ++k) s += fmt::format("set linetype {} lc rgb '{}' lw 1.5\n", k + 1, colours[k]);
  s += "set linetype cycle 8\n";
  s += "set border lw 1.2\n";
  return s;
}

}  // namespace fl::kpi
