// flowlayer export — what both deck writers share: the files of a deck, numbers as text, the
// steps of the run and between dumps, wall names, seeds, the motion variables.
#pragma once

#include "sim/export/model.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fl::sim::exporting {

/// A deck: (file name inside the output directory, content), in.flowlayer first.
using DeckFiles = std::vector<std::pair<std::string, std::string>>;

/// Shortest text that reads back to the same double.
[[nodiscard]] std::string num(double x);
/// Steps from start_time to end_time (rounded), and between dumps (at least 1).
[[nodiscard]] std::int64_t run_steps(const ExportModel& m);
[[nodiscard]] std::int64_t dump_every_steps(const ExportModel& m);
/// "wall<k>" (k from 1), the id of wall k - 1 in a deck.
[[nodiscard]] std::string wall_id(std::size_t k);
/// The n-th prime above 10000 (LIGGGHTS wants prime seeds above 10^4), n from 0, offset by the
/// setup's seed so that two seeds give two decks.
[[nodiscard]] std::int64_t prime_seed(std::uint64_t seed, int n);
/// Equal-style variable lines of a wall's motion: `t` (setup time = engine time + start) is
/// defined once by the caller. Rotation: "variable ID_w equal OMEGA(t)"; translation:
/// "variable ID_vx|vy|vz equal ...". Empty for a fixed wall.
[[nodiscard]] std::string motion_variables(const dem::Wall& w, const std::string& id);
/// True if the wall moves at some time.
[[nodiscard]] bool wall_moves(const dem::Wall& w);
/// "# ..." comment lines of the deck's head: what it is and from which setup.
[[nodiscard]] std::string deck_banner(const ExportModel& m, const std::string& engine, const std::string& setup_name);

}  // namespace fl::sim::exporting
