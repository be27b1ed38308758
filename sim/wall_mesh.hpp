// flowlayer sim — the walls of a system as a triangulated surface at a given time, for the run
// file's XDMF (ParaView draws them beside the particles, turning where they turn).
#pragma once

#include "analysis/frame.hpp"
#include "dem/walls.hpp"

#include <vector>

namespace fl::sim {

/// The walls at their pose at time t (each copied and moved by Wall::update(t), so the mesh turns
/// with the wall's own kinematics). A cylinder is a band of 2 x `segments` vertices on its radius
/// over its length (a length of 2 radii when unbounded); a rectangle two triangles; a plane whose
/// normal is a cylinder's axis (the drum's end plates) a disk of that cylinder's radius about the
/// axis, any other plane a square as wide as the largest bounded wall (0.1 m when there is none).
/// Ring and disk vertex k sits at angle 2 pi k / segments from the wall's own u axis (the one
/// Wall::update turns), so vertex 0 marks the wall's rotation angle.
analysis::WallMesh wall_mesh(const std::vector<dem::Wall>& walls, double t, int segments = 72);

}  // namespace fl::sim
