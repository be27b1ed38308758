// flowlayer — the one look of every gnuplot script flowlayer writes (`flowlayer plot`, the campaign
// and diagnose reports): image formats and their terminals, fonts, the palette, the line colours.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace fl::kpi {

enum class ImageFormat { Png, Svg, Pdf };

/// "png", "svg", "pdf".
const char* format_name(ImageFormat f);
/// The format named by an output's extension (.png, .svg, .pdf; any case); nullopt for others.
std::optional<ImageFormat> format_of_extension(const std::filesystem::path& image);
/// "png" | "svg" | "pdf" (fl::InputError naming `option` and the value otherwise).
ImageFormat parse_format(const std::string& value, const std::string& option);
/// The format of an output: `requested` when given (refused when the extension names another
/// format), else by extension, else PNG.
ImageFormat resolve_format(const std::optional<ImageFormat>& requested, const std::filesystem::path& image);

/// The head of a self-contained script: how to re-run it, `outfile` defaulting to plot.png,
/// plot.svg or plot.pdf, the terminal (pngcairo, else png; svg; pdfcairo, WIDTH/100 x HEIGHT/100
/// inches) of the given size with the shared font, `set output outfile`, NaN as missing data, the
/// grid, the shared palette (viridis) and line colours. The caller adds the title, the datablocks
/// and the plots.
std::string script_head(ImageFormat format, int width, int height);

}  // namespace fl::kpi
