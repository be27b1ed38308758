// flowlayer — the Frame: one snapshot of a particle system, shared by every reader and analysis.
// SI units throughout (m, s, kg). Axes: gravity along -z; drum axis along y (cross-section xz).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fl::analysis {

/// N x 3 row-major matrix: row i is particle i; the memory layout equals the HDF5 dataset layout.
using RowMatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Setup metadata that the analysis filters need (Algorithm 1, Appendix D of the paper).
/// Stored as attributes of /setup in our run files; set from the CLI for other codes' snapshots.
struct SetupMeta {
  std::string kind = "generic";  ///< "drum", "ledge", "incline" or "generic"
  double drum_radius = 0.0;      ///< [m] drum inner radius (kind == "drum")
  double drum_center_x = 0.0;    ///< [m] drum axis position, x
  double drum_center_z = 0.0;    ///< [m] drum axis position, z
  int ledge_axis = 1;            ///< 0=x, 1=y, 2=z: the axis across which the ledge edge lies (ledge flows in yz)
  double ledge_position = 0.0;   ///< [m] coordinate of the ledge edge on ledge_axis
  int ledge_sign = +1;           ///< retained side: ledge_sign * (P[ledge_axis] - ledge_position) > 0
  double gravity = 9.81;         ///< [m/s^2] magnitude, acting along -z
  std::string setup_text;        ///< the full setup description (TOML) the run was made from, if any
};

/// The walls of a setup at one instant as a triangulated surface (for viewers: the run file's
/// XDMF draws it beside the particles). Vertices in metres; each triangle names its wall by index.
struct WallMesh {
  RowMatX3 vertices;                                                          ///< [V,3] [m]
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;  ///< [T,3] vertex rows
  std::vector<std::int32_t> wall;                                             ///< [T] the wall of each triangle
};

struct Frame {
  double time = 0.0;  ///< [s]; the step number when time_in_steps
  /// True when `time` holds the step number, not seconds: a LIGGGHTS/LAMMPS dump read without a
  /// time step (ReadOptions::timestep) and without "ITEM: TIME".
  bool time_in_steps = false;
  std::int64_t step = -1;                    ///< integration step, -1 when unknown
  std::vector<std::int64_t> id;              ///< particle ids
  RowMatX3 position;                         ///< [m]
  RowMatX3 velocity;                         ///< [m/s]
  std::optional<RowMatX3> angular_velocity;  ///< [rad/s], when the source has it
  Eigen::VectorXd diameter;                  ///< [m]
  Eigen::VectorXd mass;                      ///< [kg]; readers fill it from diameter and density when absent
  std::vector<std::int32_t> material;        ///< material / type index; may be empty
  std::optional<RowMatX3> force;             ///< [N] contact force of the last evaluation, when asked for
  std::vector<std::int32_t> contacts;        ///< touching particles and walls per particle; may be empty
  SetupMeta setup;
  std::optional<WallMesh> walls;  ///< the walls at `time`, when the source knows them

  [[nodiscard]] std::size_t size() const { return id.size(); }
  /// Resize every per-particle field to n (contents unspecified).
  void resize(std::size_t n, bool with_angular_velocity);
  /// Throws fl::InputError naming `where` and the offending field/particle if sizes differ
  /// or any value is NaN/inf or a diameter/mass is not positive.
  void validate(const std::string& where) const;
};

}  // namespace fl::analysis
