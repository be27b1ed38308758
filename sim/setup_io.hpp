// flowlayer sim — the one TOML binding of every setup (datasets/setups/*.toml, the
// /setup/setup_toml of run files and checkpoints), and the protocols as setup files.
//
// Every parameter a user can set is bound once, to a section and a key (doc/setups.md lists
// them): the geometry and protocol of each setup, the PSD, every material and interaction, every
// field of the contact law, the seed and thread count, and the drum's neighbour skin. Writing
// prints every bound key, floats in their shortest round-trip form. Reading starts from a base
// setup and sets only the keys present; an unknown key, a value of the wrong type, a number
// that is not finite, or an impossible value is an fl::InputError naming the file, the line and
// the dotted key.
//
// Protocols: "paper" is the built-in defaults; any other protocol P of a setup K is the overlay
// file K.P.toml in the setups directory (datasets/setups, installed or in the source tree, or
// $FLOWLAYER_SETUPS).
#pragma once

#include "sim/setup.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fl::sim {

/// The shortest text that reads back as exactly `x`, always with a fraction or an exponent so
/// that TOML reads a float ("0.3", "1.0", "3.3e+07", "-0.0", "inf"): every TOML float the
/// software writes (setups, campaign overlays and run ids, diagnose overlays) is this text.
[[nodiscard]] std::string toml_float(double x);

/// The setup as TOML: every bound key, readable by read_setup.
[[nodiscard]] std::string to_toml(const Setup& setup);
[[nodiscard]] std::string to_toml(const dem::DrumParams& p);
[[nodiscard]] std::string to_toml(const dem::LedgeParams& p);
[[nodiscard]] std::string to_toml(const dem::InclineParams& p);

/// `base` with the keys of the TOML `text` set; `source` names the text in errors. A
/// [setup] kind, if given, must be base's kind. The result is validated.
[[nodiscard]] Setup read_setup(const std::string& text, const std::string& source, const Setup& base);
/// A complete setup from text that names its kind ([setup] kind), over that kind's defaults.
[[nodiscard]] Setup read_setup(const std::string& text, const std::string& source);

/// read_setup for one kind.
dem::DrumParams drum_from_toml(const std::string& text, const std::string& source,
                               const dem::DrumParams& base = dem::DrumParams{});
dem::LedgeParams ledge_from_toml(const std::string& text, const std::string& source,
                                 const dem::LedgeParams& base = dem::LedgeParams{});
dem::InclineParams incline_from_toml(const std::string& text, const std::string& source,
                                     const dem::InclineParams& base = dem::InclineParams{});

/// The text of a file; fl::InputError naming it if it cannot be read.
[[nodiscard]] std::string read_text_file(const std::filesystem::path& file);
/// `base` with the setup file `file` applied (read_setup on its text, named by its path).
[[nodiscard]] Setup apply_setup_file(const Setup& base, const std::filesystem::path& file);

/// Where the protocol overlays are: $FLOWLAYER_SETUPS if set and not empty, else the setups/ of
/// datasets_directory() (the installed datasets, or the source tree's; sim/datasets_dir.hpp).
[[nodiscard]] std::filesystem::path setups_directory();
/// The protocols of a kind: "paper" first, then every overlay KIND.NAME.toml in `dir`, sorted.
[[nodiscard]] std::vector<std::string> protocol_names(SetupKind kind,
                                                      const std::filesystem::path& dir = setups_directory());
/// The setup a run starts from: the built-in defaults ("paper"), then the protocol's overlay,
/// then the user's setup file. An unknown protocol is an fl::InputError on --protocol listing
/// the available ones.
[[nodiscard]] Setup resolve_setup(SetupKind kind, const std::string& protocol,
                                  const std::optional<std::filesystem::path>& setup_file = std::nullopt);

}  // namespace fl::sim
