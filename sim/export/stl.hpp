// flowlayer export — a wall as an ASCII STL mesh (LIGGGHTS `fix mesh/surface`), at its
// reference pose: a rectangle as two triangles, the inner surface of a cylinder as a ring of
// facets tangent to it along their middle lines (facet 0 at the wall's lowest line for a drum), an infinite plane as
// the rectangle where it cuts the domain (LIGGGHTS drops mesh elements outside its box). Lengths in metres.
#pragma once

#include "dem/neighbours.hpp"
#include "dem/walls.hpp"

#include <string>

namespace fl::sim::exporting {

/// Facets around a cylinder of radius R so that the facets' vertex lines are at most
/// `max_deviation` outside it: n = ceil(pi / acos(R / (R + max_deviation))), at least 24.
[[nodiscard]] int cylinder_facets(double R, double max_deviation);

/// The STL text of `wall` ("solid NAME" ... "endsolid NAME"); an unbounded cylinder spans the
/// domain along its axis. `facets` is used for cylinders.
[[nodiscard]] std::string wall_stl(const dem::Wall& wall, const std::string& name, const dem::Domain& domain,
                                   int facets);

}  // namespace fl::sim::exporting
