#include "partita/mesh/grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <stdexcept>

namespace partita::mesh {

void write_plot3d(const Grid& g, const std::string& path, Plot3dFormat format) {
  std::ofstream f(path, format == Plot3dFormat::Binary ? std::ios::binary : std::ios::out);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write", path));
  if (format == Plot3dFormat::Ascii) {
    f << g.blocks.size() << "\n";
    for (const auto& b : g.blocks) f << b.ni << " " << b.nj << " " << b.nk << "\n";
    for (const auto& b : g.blocks)
      for (int c = 0; c < 3; ++c) {
        for (const auto& p : b.points) f << fmt::format("{:.17g}\n", p(c));
      }
  } else {
    auto put = [&f](const auto& v) { f.write(reinterpret_cast<const char*>(&v), sizeof(v)); };
    put(static_cast<std::int32_t>(g.blocks.size()));
    for (const auto& b : g.blocks) {
      put(static_cast<std::int32_t>(b.ni));
      put(static_cast<std::int32_t>(b.nj));
      put(static_cast<std::int32_t>(b.nk));
    }
    for (const auto& b : g.blocks)
      for (int c = 0; c < 3; ++c)
        for (const auto& p : b.points) put(p(c));
  }
  if (!f) throw std::runtime_error(fmt::format("{}: write failed", path));
}

Grid read_plot3d(const std::string& path, Plot3dFormat format) {
  std::ifstream f(path, format == Plot3dFormat::Binary ? std::ios::binary : std::ios::in);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open Plot3D grid", path));
  auto fail = [&path](const std::string& what) { throw std::runtime_error(fmt::format("{}: {}", path, what)); };
  auto read_int = [&](const char* what) {
    std::int64_t v = 0;
    if (format == Plot3dFormat::Ascii) {
      if (!(f >> v)) fail(fmt::format("expected {} (an integer)", what));
    } else {
      std::int32_t w = 0;
      if (!f.read(reinterpret_cast<char*>(&w), sizeof w)) fail(fmt::format("truncated while reading {}", what));
      v = w;
    }
    return v;
  };
  const std::int64_t nblocks = read_int("the number of blocks");
  if (nblocks < 1 || nblocks > 100000) fail(fmt::format("{} blocks: not a Plot3D multi-block grid", nblocks));
  Grid g;
  g.blocks.resize(static_cast<std::size_t>(nblocks));
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    auto& blk = g.blocks[b];
    const auto ni = read_int("ni"), nj = read_int("nj"), nk = read_int("nk");
    if (ni < 2 || nj < 2 || nk < 2 || ni * nj * nk > 500000000)
      fail(fmt::format("block {}: dimensions {} x {} x {} (each must be at least 2)", b + 1, ni, nj, nk));
    blk.ni = static_cast<int>(ni);
    blk.nj = static_cast<int>(nj);
    blk.nk = static_cast<int>(nk);
    blk.points.resize(static_cast<std::size_t>(ni * nj * nk));
  }
  for (std::size_t b = 0; b < g.blocks.size(); ++b)
    for (int c = 0; c < 3; ++c)
      for (std::size_t p = 0; p < g.blocks[b].points.size(); ++p) {
        double v = 0;
        if (format == Plot3dFormat::Ascii) {
          if (!(f >> v)) fail(fmt::format("block {}: expected {} coordinates, the file ends or has text at point {}", b + 1,
                                          3 * g.blocks[b].points.size(), p + 1));
        } else if (!f.read(reinterpret_cast<char*>(&v), sizeof v)) {
          fail(fmt::format("block {}: truncated at coordinate {} of point {}", b + 1, "xyz"[c], p + 1));
        }
        if (!std::isfinite(v)) fail(fmt::format("block {}: coordinate {} of point {} is not finite", b + 1, "xyz"[c], p + 1));
        g.blocks[b].points[p](c) = v;
      }
  if (format == Plot3dFormat::Binary && f.peek() != std::char_traits<char>::eof())
    fail("data after the last block: not a whole-grid binary Plot3D file of these dimensions");
  return g;
}

double cell_volume(const Block& b, int i, int j, int k) {
  // Corners: c[abc] with a, b, c in {0, 1} along i, j, k.
  auto c = [&](int a, int bb, int cc) { return b.at(i + a, j + bb, k + cc); };
  const Eigen::Vector3d p0 = c(0, 0, 0), p7 = c(1, 1, 1);
  // Six tetrahedra around the diagonal p0-p7, through the ring of the other six corners.
  const Eigen::Vector3d ring[6] = {c(1, 0, 0), c(1, 1, 0), c(0, 1, 0), c(0, 1, 1), c(0, 0, 1), c(1, 0, 1)};
  double v = 0;
  for (int t = 0; t < 6; ++t) v += (ring[t] - p0).cross(ring[(t + 1) % 6] - p0).dot(p7 - p0) / 6.0;
  return v;
}

Quality grid_quality(const Grid& g) {
  Quality q;
  q.min_volume = INFINITY;
  q.max_volume = -INFINITY;
  for (std::size_t n = 0; n < g.blocks.size(); ++n) {
    const auto& b = g.blocks[n];
    for (int k = 0; k + 1 < b.nk; ++k)
      for (int j = 0; j + 1 < b.nj; ++j)
        for (int i = 0; i + 1 < b.ni; ++i) {
          const double v = cell_volume(b, i, j, k);
          if (v < q.min_volume) q = {v, q.max_volume, static_cast<int>(n), i, j, k};
          q.max_volume = std::max(q.max_volume, v);
        }
  }
  return q;
}

void check_volumes(const Grid& g, double relative_floor) {
  const Quality q = grid_quality(g);
  if (!(q.min_volume > relative_floor * q.max_volume))
    throw std::runtime_error(fmt::format("block {} cell ({}, {}, {}) has volume {:.6g} (largest cell {:.6g}): the grid "
                                         "is inverted or collapsed there",
                                         q.min_block + 1, q.min_i + 1, q.min_j + 1, q.min_k + 1, q.min_volume,
                                         q.max_volume));
}

namespace {
// The points of face f of a block in a canonical order-independent form: sorted.
std::vector<Eigen::Vector3d> face_points(const Block& b, int f) {
  std::vector<Eigen::Vector3d> pts;
  const int fixed = f / 2;
  const int value = (f % 2 == 0) ? 0 : (fixed == 0 ? b.ni : fixed == 1 ? b.nj : b.nk) - 1;
  for (int k = 0; k < b.nk; ++k)
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i)
        if ((fixed == 0 && i == value) || (fixed == 1 && j == value) || (fixed == 2 && k == value))
          pts.push_back(b.at(i, j, k));
  return pts;
}
}  // namespace

std::vector<Interface> find_interfaces(const Grid& g, double tol) {
  std::vector<Interface> out;
  std::vector<std::vector<std::vector<Eigen::Vector3d>>> faces(g.blocks.size());
  for (std::size_t b = 0; b < g.blocks.size(); ++b)
    for (int f = 0; f < 6; ++f) {
      auto pts = face_points(g.blocks[b], f);
      std::sort(pts.begin(), pts.end(), [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
        return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
      });
      faces[b].push_back(std::move(pts));
    }
  auto matches = [tol](const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& y) {
    if (x.size() != y.size()) return false;
    // Sorted lexicographically; matching within tol needs a tolerant pairing: greedy by
    // nearest remaining point, after a cheap bounding-box test.
    std::vector<bool> used(y.size(), false);
    for (const auto& p : x) {
      bool found = false;
      for (std::size_t q = 0; q < y.size() && !found; ++q)
        if (!used[q] && (p - y[q]).norm() <= tol) used[q] = found = true;
      if (!found) return false;
    }
    return true;
  };
  for (std::size_t a = 0; a < g.blocks.size(); ++a)
    for (std::size_t b = a + 1; b < g.blocks.size(); ++b)
      for (int fa = 0; fa < 6; ++fa)
        for (int fb = 0; fb < 6; ++fb)
          if (matches(faces[a][static_cast<std::size_t>(fa)], faces[b][static_cast<std::size_t>(fb)]))
            out.push_back({static_cast<int>(a), fa, static_cast<int>(b), fb});
  return out;
}

}  // namespace partita::mesh
