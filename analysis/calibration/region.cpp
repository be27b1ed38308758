// flowlayer — CI regions by marching squares (see region.hpp).
#include "analysis/calibration/region.hpp"

#include <boost/geometry.hpp>  // the algorithms with their default strategies

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace fl::calibration {

namespace {

using Id = std::uint64_t;

/// Node values this close to lo or hi (relative to the sampled range) count as ties.
constexpr double kTieFraction = 1e-9;

/// The sampling grid and the ids of the points a cell polygon can have: grid nodes, and the
/// crossings of lo and hi strictly inside a grid edge. A point's coordinates are a function of
/// its id alone, so the two cells that share an edge share its points exactly.
class Sampling {
 public:
  Sampling(const std::function<double(double, double)>& f, const Bounds& box, double lo, double hi, std::size_t nx,
           std::size_t ny)
      : nx_(nx), ny_(ny), lo_(lo), hi_(hi), xs_(nx + 1), ys_(ny + 1), values_((nx + 1) * (ny + 1)) {
    for (std::size_t i = 0; i <= nx; ++i) {
      xs_[i] =
          i == nx ? box.x_max : box.x_min + (box.x_max - box.x_min) * static_cast<double>(i) / static_cast<double>(nx);
    }
    for (std::size_t j = 0; j <= ny; ++j) {
      ys_[j] =
          j == ny ? box.y_max : box.y_min + (box.y_max - box.y_min) * static_cast<double>(j) / static_cast<double>(ny);
    }
    for (std::size_t i = 0; i <= nx; ++i) {
      for (std::size_t j = 0; j <= ny; ++j) {
        const double v = f(xs_[i], ys_[j]);
        if (!std::isfinite(v)) {
          throw std::invalid_argument("extract_region: f(" + std::to_string(xs_[i]) + ", " + std::to_string(ys_[j]) +
                                      ") is not finite");
        }
        values_[i * (ny + 1) + j] = v;
      }
    }
    // Generic position: a node value within delta of lo or hi moves to delta inside the band, so
    // no node lies on a threshold, every crossing is at least delta / (value range) of an edge
    // away from its nodes, and the region never touches itself at a node.
    const auto [vmin, vmax] = std::minmax_element(values_.begin(), values_.end());
    const double delta = std::min(kTieFraction * (*vmax - *vmin), 0.25 * (hi - lo));
    for (double& v : values_) {
      if (std::abs(v - lo) <= delta) v = lo + delta;
      if (std::abs(v - hi) <= delta) v = hi - delta;
    }
    horizontal_base_ = static_cast<Id>((nx + 1) * (ny + 1));
    vertical_base_ = horizontal_base_ + static_cast<Id>(2 * nx * (ny + 1));
  }

  [[nodiscard]] std::size_t nx() const { return nx_; }
  [[nodiscard]] std::size_t ny() const { return ny_; }
  [[nodiscard]] Id id_count() const { return vertical_base_ + static_cast<Id>(2 * (nx_ + 1) * ny_); }

  /// The in-band points of the grid edge from node (i0, j0) to its right (horizontal) or upper
  /// neighbour, in order from that node; appended to out reversed when `reverse`.
  void edge_points(std::size_t i0, std::size_t j0, bool horizontal, bool reverse, std::vector<Id>& out) const {
    const std::size_t i1 = horizontal ? i0 + 1 : i0;
    const std::size_t j1 = horizontal ? j0 : j0 + 1;
    const double v0 = value(i0, j0);
    const double v1 = value(i1, j1);
    Id pts[2];
    int n = 0;
    if (inside(v0)) pts[n++] = node_id(i0, j0);
    // f is linear along the edge: at most one entry and one exit, lo met first when f rises.
    const double first = v0 < v1 ? lo_ : hi_;
    const double second = v0 < v1 ? hi_ : lo_;
    if (crosses(v0, v1, first)) pts[n++] = crossing_id(i0, j0, horizontal, first == hi_);
    if (crosses(v0, v1, second)) pts[n++] = crossing_id(i0, j0, horizontal, second == hi_);
    if (inside(v1)) pts[n++] = node_id(i1, j1);
    // (n <= 2: the band along a linear edge is one segment)
    if (reverse) {
      for (int k = n - 1; k >= 0; --k) out.push_back(pts[k]);
    } else {
      for (int k = 0; k < n; ++k) out.push_back(pts[k]);
    }
  }

  /// The mean of the cell's four node values lies in the band.
  [[nodiscard]] bool centre_inside(std::size_t i, std::size_t j) const {
    return inside(0.25 * (value(i, j) + value(i + 1, j) + value(i, j + 1) + value(i + 1, j + 1)));
  }

  [[nodiscard]] Point point(Id id) const {
    if (id < horizontal_base_) {
      const auto k = static_cast<std::size_t>(id);
      return {xs_[k / (ny_ + 1)], ys_[k % (ny_ + 1)]};
    }
    const bool horizontal = id < vertical_base_;
    const auto k = static_cast<std::size_t>(id - (horizontal ? horizontal_base_ : vertical_base_));
    const bool at_hi = (k % 2) == 1;
    const std::size_t edge = k / 2;
    const std::size_t i0 = horizontal ? edge / (ny_ + 1) : edge / ny_;
    const std::size_t j0 = horizontal ? edge % (ny_ + 1) : edge % ny_;
    const std::size_t i1 = horizontal ? i0 + 1 : i0;
    const std::size_t j1 = horizontal ? j0 : j0 + 1;
    const double v0 = value(i0, j0);
    const double v1 = value(i1, j1);
    const double t = ((at_hi ? hi_ : lo_) - v0) / (v1 - v0);
    return {xs_[i0] + t * (xs_[i1] - xs_[i0]), ys_[j0] + t * (ys_[j1] - ys_[j0])};
  }

 private:
  [[nodiscard]] double value(std::size_t i, std::size_t j) const { return values_[i * (ny_ + 1) + j]; }
  [[nodiscard]] bool inside(double v) const { return lo_ <= v && v <= hi_; }
  static bool crosses(double v0, double v1, double level) {
    return std::isfinite(level) && ((v0 < level && level < v1) || (v1 < level && level < v0));
  }
  [[nodiscard]] Id node_id(std::size_t i, std::size_t j) const { return static_cast<Id>(i * (ny_ + 1) + j); }
  [[nodiscard]] Id crossing_id(std::size_t i0, std::size_t j0, bool horizontal, bool at_hi) const {
    const std::size_t edge = horizontal ? i0 * (ny_ + 1) + j0 : i0 * ny_ + j0;
    return (horizontal ? horizontal_base_ : vertical_base_) + static_cast<Id>(2 * edge + (at_hi ? 1 : 0));
  }

  std::size_t nx_, ny_;
  double lo_, hi_;
  std::vector<double> xs_, ys_, values_;
  Id horizontal_base_ = 0, vertical_base_ = 0;
};

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }
double dot(const Point& a, const Point& b) { return a.x() * b.x() + a.y() * b.y(); }
Point minus(const Point& a, const Point& b) { return {a.x() - b.x(), a.y() - b.y()}; }

/// Shoelace area: positive for a counter-clockwise ring (open: last point != first).
double signed_area(const std::vector<Point>& ring) {
  double s = 0.0;
  for (std::size_t k = 0; k < ring.size(); ++k) s += cross(ring[k], ring[(k + 1) % ring.size()]);
  return 0.5 * s;
}

/// Drops the points that lie exactly on the straight segment between their neighbours (the
/// runs of grid-aligned boundary), keeping at least three.
std::vector<Point> drop_collinear(const std::vector<Point>& ring) {
  const std::size_t n = ring.size();
  std::vector<Point> out;
  std::size_t removed = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Point d_in = minus(ring[k], ring[(k + n - 1) % n]);
    const Point d_out = minus(ring[(k + 1) % n], ring[k]);
    if (cross(d_in, d_out) == 0.0 && dot(d_in, d_out) > 0.0 && n - removed > 3) {
      ++removed;
      continue;
    }
    out.push_back(ring[k]);
  }
  return out;
}

}  // namespace

MultiPolygon extract_region(const std::function<double(double, double)>& f, const Bounds& box, double lo, double hi,
                            const RegionOptions& options) {
  if (std::isnan(lo) || std::isnan(hi) || lo > hi) throw std::invalid_argument("extract_region: need lo <= hi");
  if (!(box.x_max > box.x_min) || !(box.y_max > box.y_min) || !std::isfinite(box.x_min) || !std::isfinite(box.x_max) ||
      !std::isfinite(box.y_min) || !std::isfinite(box.y_max)) {
    throw std::invalid_argument("extract_region: the box is empty or not finite");
  }
  if (options.nx == 0 || options.ny == 0) throw std::invalid_argument("extract_region: nx and ny must be >= 1");
  if (lo == hi) return {};  // {f = lo} has no area
  const Sampling grid(f, box, lo, hi, options.nx, options.ny);

  // Every cell's polygon, clockwise; a directed edge met reversed is shared with a neighbour
  // and cancels, what stays is the region's boundary (region on the right of every edge).
  const Id stride = grid.id_count();
  const auto key = [stride](Id a, Id b) { return a * stride + b; };
  std::unordered_set<Id> edges;
  struct Entry {
    Id id;
    int first_side, last_side;  ///< the cell sides the point lies on (two for an in-band corner)
  };
  std::vector<Entry> boundary;
  std::vector<Id> cell, piece;
  const auto add_piece = [&](const std::vector<Id>& ids) {
    if (ids.size() < 3) return;  // no area (three distinct boundary points are never collinear)
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const Id a = ids[k];
      const Id b = ids[(k + 1) % ids.size()];
      if (!edges.erase(key(b, a))) edges.insert(key(a, b));
    }
  };
  for (std::size_t i = 0; i < grid.nx(); ++i) {
    for (std::size_t j = 0; j < grid.ny(); ++j) {
      boundary.clear();
      for (int side = 0; side < 4; ++side) {
        cell.clear();
        if (side == 0) grid.edge_points(i, j, false, false, cell);     // west, upwards
        if (side == 1) grid.edge_points(i, j + 1, true, false, cell);  // north, rightwards
        if (side == 2) grid.edge_points(i + 1, j, false, true, cell);  // east, downwards
        if (side == 3) grid.edge_points(i, j, true, true, cell);       // south, leftwards
        for (Id id : cell) {
          if (!boundary.empty() && boundary.back().id == id) {
            boundary.back().last_side = side;  // the corner shared with the previous side
          } else {
            boundary.push_back({id, side, side});
          }
        }
      }
      if (boundary.size() > 1 && boundary.front().id == boundary.back().id) {
        boundary.front().first_side = boundary.back().first_side;
        boundary.pop_back();
      }
      // Arcs: runs of the cell boundary inside the band; consecutive points on no common side
      // are joined by a chord through the cell, a break between arcs.
      const std::size_t n = boundary.size();
      std::vector<std::size_t> breaks;  // break after boundary[k]
      for (std::size_t k = 0; k < n; ++k) {
        if (boundary[k].last_side != boundary[(k + 1) % n].first_side) breaks.push_back(k);
      }
      if (breaks.size() <= 1 || grid.centre_inside(i, j)) {
        // One arc, or a saddle whose centre (mean of the corners) is in the band: one polygon.
        piece.clear();
        for (const Entry& e : boundary) piece.push_back(e.id);
        add_piece(piece);
        continue;
      }
      // A saddle with its centre outside the band: each arc is its own polygon.
      for (std::size_t b = 0; b < breaks.size(); ++b) {
        piece.clear();
        const std::size_t from = breaks[b] + 1;
        const std::size_t to = breaks[(b + 1) % breaks.size()];  // inclusive
        for (std::size_t k = from % n;; k = (k + 1) % n) {
          piece.push_back(boundary[k].id);
          if (k == to) break;
        }
        add_piece(piece);
      }
    }
  }

  std::unordered_map<Id, std::vector<Id>> out_edges;
  for (Id e : edges) out_edges[e / stride].push_back(e % stride);

  // Walk the boundary into closed walks. Where several boundary edges leave a vertex (the region
  // touches itself there) take the sharpest right turn: it pairs each arriving edge with the
  // leaving edge of the same region sector, so parts that only touch at the vertex get rings of
  // their own. A walk that still passes a vertex twice (the touching sectors are joined
  // elsewhere and enclose a hole) is split there into simple rings: the outer ring and a hole
  // that touches it at that vertex.
  std::vector<std::vector<Point>> outers, holes;
  const auto add_ring = [&](const std::vector<Id>& ids) {
    std::vector<Point> ring;
    ring.reserve(ids.size());
    for (Id id : ids) ring.push_back(grid.point(id));
    ring = drop_collinear(ring);
    (signed_area(ring) < 0.0 ? outers : holes).push_back(std::move(ring));
  };
  std::unordered_set<Id> used;
  for (const auto& [start_from, starts] : out_edges) {
    for (Id start_to : starts) {
      if (used.count(key(start_from, start_to))) continue;
      std::vector<Id> walk{start_from};
      used.insert(key(start_from, start_to));
      Id u = start_from, v = start_to;
      for (;;) {
        const Point pv = grid.point(v);
        const Point d_in = minus(pv, grid.point(u));
        Id best = 0;
        bool found = false, closes = false;
        double best_turn = std::numeric_limits<double>::infinity();
        for (Id w : out_edges[v]) {
          const bool is_start = v == start_from && w == start_to;
          if (!is_start && used.count(key(v, w))) continue;
          const Point d_out = minus(grid.point(w), pv);
          const double turn = std::atan2(cross(d_in, d_out), dot(d_in, d_out));
          if (turn < best_turn) {
            best_turn = turn;
            best = w;
            found = true;
            closes = is_start;
          }
        }
        if (!found) throw std::logic_error("extract_region: open boundary");
        if (closes) break;
        walk.push_back(v);
        used.insert(key(v, best));
        u = v;
        v = best;
      }
      // Split at repeated vertices: a vertex met again closes the loop since its first visit.
      std::vector<Id> stack;
      std::unordered_map<Id, std::size_t> position;
      for (Id id : walk) {
        const auto it = position.find(id);
        if (it == position.end()) {
          position.emplace(id, stack.size());
          stack.push_back(id);
          continue;
        }
        const std::size_t p = it->second;
        add_ring(std::vector<Id>(stack.begin() + static_cast<std::ptrdiff_t>(p), stack.end()));
        for (std::size_t k = p + 1; k < stack.size(); ++k) position.erase(stack[k]);
        stack.resize(p + 1);
      }
      add_ring(stack);
    }
  }

  // Parts and holes far below a cell's area are what a node within delta of a threshold leaves
  // behind (a sliver around a tied corner), not a region.
  const double min_area = kTieFraction * (box.x_max - box.x_min) * (box.y_max - box.y_min) /
                          (static_cast<double>(options.nx) * static_cast<double>(options.ny));
  std::erase_if(outers, [&](const std::vector<Point>& r) { return -signed_area(r) < min_area; });
  std::erase_if(holes, [&](const std::vector<Point>& r) { return signed_area(r) < min_area; });

  MultiPolygon region;
  std::vector<double> outer_area;
  for (const auto& ring : outers) {
    Polygon p;
    p.outer().assign(ring.begin(), ring.end());
    p.outer().push_back(ring.front());
    outer_area.push_back(-signed_area(ring));
    region.push_back(std::move(p));
  }
  for (const auto& ring : holes) {
    // The smallest outer ring that holds a vertex of the hole strictly inside.
    std::size_t owner = region.size();
    for (const Point& q : ring) {
      for (std::size_t k = 0; k < region.size(); ++k) {
        if (boost::geometry::within(q, region[k].outer()) &&
            (owner == region.size() || outer_area[k] < outer_area[owner]))
          owner = k;
      }
      if (owner != region.size()) break;
    }
    if (owner == region.size()) throw std::logic_error("extract_region: a hole lies in no outer ring");
    Polygon::ring_type inner(ring.begin(), ring.end());
    inner.push_back(ring.front());
    region[owner].inners().push_back(std::move(inner));
  }

  boost::geometry::correct(region);
  std::string why;
  if (!boost::geometry::is_valid(region, why)) {
    // Spikes: slivers whose width is at the rounding level of the crossing points.
    boost::geometry::remove_spikes(region);
    boost::geometry::correct(region);
    if (!boost::geometry::is_valid(region, why)) throw std::logic_error("extract_region: invalid polygons: " + why);
  }
  return region;
}

MultiPolygon extract_region(const GridSurface& surface, double lo, double hi, const RegionOptions& options) {
  return extract_region([&surface](double x, double y) { return surface(x, y); }, surface.bounds(), lo, hi, options);
}

MultiPolygon extract_region(const QuadraticSurface& surface, double lo, double hi, const RegionOptions& options) {
  return extract_region([&surface](double x, double y) { return surface(x, y); }, surface.bounds(), lo, hi, options);
}

}  // namespace fl::calibration
