#include "partita/grid/generators.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>

#include "partita/coupling/case_file.hpp"

namespace partita::grid {

std::vector<double> uniform_distribution(int n) {
  std::vector<double> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) s[static_cast<std::size_t>(i)] = static_cast<double>(i) / (n - 1);
  return s;
}

std::vector<double> two_sided_tanh(int n, double delta) {
  if (delta <= 0) return uniform_distribution(n);
  auto s = uniform_distribution(n);
  for (auto& v : s) v = 0.5 * (1.0 + std::tanh(delta * (v - 0.5)) / std::tanh(0.5 * delta));
  s.front() = 0.0;
  s.back() = 1.0;
  return s;
}

std::vector<double> geometric_distribution(int n, double first) {
  const int intervals = n - 1;
  if (!(first > 0) || first * intervals >= 1.0) return uniform_distribution(n);
  // Solve first * (r^m - 1) / (r - 1) = 1 for the growth ratio r > 1 by bisection.
  double lo = 1.0 + 1e-12, hi = 10.0;
  auto total = [&](double r) { return first * (std::pow(r, intervals) - 1.0) / (r - 1.0); };
  while (total(hi) < 1.0) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) < 1.0 ? lo : hi) = mid;
  }
  const double r = 0.5 * (lo + hi);
  std::vector<double> s(static_cast<std::size_t>(n), 0.0);
  double h = first;
  for (int i = 1; i < n; ++i, h *= r) s[static_cast<std::size_t>(i)] = s[static_cast<std::size_t>(i - 1)] + h;
  for (auto& v : s) v /= s.back();
  return s;
}

void check_generated(const Grid& g, const std::string& generator) {
  try {
    check_conditions(g);
    check_interfaces(g, default_tolerance(g));
    check_volumes(g);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{} grid generator produced a bad grid: {}", generator, e.what()));
  }
}

namespace {
// Splits n points into `parts` blocks sharing the cut points; returns the start indices.
std::vector<int> split_points(int n, int parts, const char* axis) {
  if (parts < 1 || (n - 1) < parts)
    throw std::runtime_error(fmt::format("cannot split {} points along {} into {} blocks", n, axis, parts));
  std::vector<int> starts;
  for (int p = 0; p <= parts; ++p) starts.push_back(static_cast<int>(std::lround(static_cast<double>(p) * (n - 1) / parts)));
  return starts;
}

// Marks every face found joined to another as an interface.
void attach_interfaces(Grid& g) {
  g.interfaces = find_interfaces(g, default_tolerance(g));
  // Generated partners differ by round-off (sin(pi) != 0); make them identical.
  for (const auto& i : g.interfaces) {
    const auto pa = face_point_indices(g.blocks[static_cast<std::size_t>(i.a)], i.face_a);
    for (std::size_t p = 0; p < pa.size(); ++p)
      g.blocks[static_cast<std::size_t>(i.b)].points[i.map[p]] = g.blocks[static_cast<std::size_t>(i.a)].points[pa[p]];
  }
  for (const auto& i : g.interfaces) {
    g.blocks[static_cast<std::size_t>(i.a)].faces[static_cast<std::size_t>(i.face_a)] = {Boundary::Interface, ""};
    g.blocks[static_cast<std::size_t>(i.b)].faces[static_cast<std::size_t>(i.face_b)] = {Boundary::Interface, ""};
  }
}

// Monotone piecewise-cubic (Fritsch–Carlson) interpolation of y(x) at xq.
double pchip(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  const std::size_t n = x.size();
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), xq) - x.begin()) - 1;
  auto slope = [&](std::size_t i) { return (y[i + 1] - y[i]) / (x[i + 1] - x[i]); };
  auto deriv = [&](std::size_t i) {
    if (i == 0) return slope(0);
    if (i == n - 1) return slope(n - 2);
    const double a = slope(i - 1), b = slope(i);
    if (a * b <= 0) return 0.0;
    const double w1 = 2 * (x[i + 1] - x[i]) + (x[i] - x[i - 1]), w2 = (x[i + 1] - x[i]) + 2 * (x[i] - x[i - 1]);
    return (w1 + w2) / (w1 / a + w2 / b);
  };
  const double h = x[k + 1] - x[k], t = (xq - x[k]) / h;
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t), h01 = t * t * (3 - 2 * t),
               h11 = t * t * (t - 1);
  return h00 * y[k] + h10 * h * deriv(k) + h01 * y[k + 1] + h11 * h * deriv(k + 1);
}
}  // namespace

Grid box_grid(const BoxSpec& s) {
  std::array<std::vector<double>, 3> dist;
  for (int a = 0; a < 3; ++a) {
    if (s.points[static_cast<std::size_t>(a)] < 2) throw std::runtime_error("box grid: at least 2 points per axis");
    if (!(s.lengths[static_cast<std::size_t>(a)] > 0)) throw std::runtime_error("box grid: lengths must be positive");
    dist[static_cast<std::size_t>(a)] = two_sided_tanh(s.points[static_cast<std::size_t>(a)], s.clustering[static_cast<std::size_t>(a)]);
  }
  const double shear = std::tan(s.skew_degrees * M_PI / 180.0);
  const auto si = split_points(s.points[0], s.blocks[0], "i"), sj = split_points(s.points[1], s.blocks[1], "j"),
             sk = split_points(s.points[2], s.blocks[2], "k");
  Grid g;
  for (int bk = 0; bk < s.blocks[2]; ++bk)
    for (int bj = 0; bj < s.blocks[1]; ++bj)
      for (int bi = 0; bi < s.blocks[0]; ++bi) {
        Block b;
        b.name = fmt::format("box-{}-{}-{}", bi + 1, bj + 1, bk + 1);
        const int i0 = si[static_cast<std::size_t>(bi)], j0 = sj[static_cast<std::size_t>(bj)], k0 = sk[static_cast<std::size_t>(bk)];
        b.ni = si[static_cast<std::size_t>(bi) + 1] - i0 + 1;
        b.nj = sj[static_cast<std::size_t>(bj) + 1] - j0 + 1;
        b.nk = sk[static_cast<std::size_t>(bk) + 1] - k0 + 1;
        for (int k = 0; k < b.nk; ++k)
          for (int j = 0; j < b.nj; ++j)
            for (int i = 0; i < b.ni; ++i) {
              const double y = s.origin[1] + s.lengths[1] * dist[1][static_cast<std::size_t>(j0 + j)];
              b.points.emplace_back(s.origin[0] + s.lengths[0] * dist[0][static_cast<std::size_t>(i0 + i)] + (y - s.origin[1]) * shear,
                                    y, s.origin[2] + s.lengths[2] * dist[2][static_cast<std::size_t>(k0 + k)]);
            }
        const std::array<bool, kFaces> outer = {bi == 0, bi == s.blocks[0] - 1, bj == 0,
                                                bj == s.blocks[1] - 1, bk == 0, bk == s.blocks[2] - 1};
        for (int f = 0; f < kFaces; ++f)
          if (outer[static_cast<std::size_t>(f)]) b.faces[static_cast<std::size_t>(f)] = s.faces[static_cast<std::size_t>(f)];
        g.blocks.push_back(std::move(b));
      }
  attach_interfaces(g);
  // A wall patch split over several blocks gets one patch per block face.
  std::map<std::string, int> uses;
  for (const auto& b : g.blocks)
    for (const auto& f : b.faces)
      if (f.kind == Boundary::Wall) ++uses[f.patch];
  for (auto& b : g.blocks)
    for (auto& f : b.faces)
      if (f.kind == Boundary::Wall && uses[f.patch] > 1) f.patch += "-" + b.name.substr(4);
  check_generated(g, "box");
  return g;
}

double nozzle_height(const NozzleSpec& s, double x) {
  const auto& X = s.x;
  if (x <= X.front()) return s.height.front();
  if (x >= X.back()) return s.height.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(X.begin(), X.end(), x) - X.begin());
  const double w = (x - X[k - 1]) / (X[k] - X[k - 1]);
  return (1 - w) * s.height[k - 1] + w * s.height[k];
}

Grid nozzle_grid(const NozzleSpec& s) {
  if (s.x.size() < 2 || s.x.size() != s.height.size())
    throw std::runtime_error("nozzle grid: need at least two stations x, and one height per station");
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    if (k > 0 && !(s.x[k] > s.x[k - 1])) throw std::runtime_error("nozzle grid: the stations x must increase");
    if (!(s.height[k] > 0)) throw std::runtime_error("nozzle grid: heights must be positive");
  }
  BoxSpec box;
  box.origin = {s.x.front(), -0.5, 0.0};
  box.lengths = {s.x.back() - s.x.front(), 1.0, s.depth};
  box.points = s.points;
  box.clustering = s.clustering;
  box.blocks = s.blocks;
  box.faces = s.faces;
  Grid g = box_grid(box);
  for (auto& b : g.blocks)
    for (auto& p : b.points) p.y() *= nozzle_height(s, p.x());
  check_generated(g, "nozzle");
  return g;
}

Grid cylinder_o_grid(const CylinderSpec& s) {
  if (!(s.radius > 0 && s.outer_radius > s.radius && s.depth > 0))
    throw std::runtime_error("cylinder grid: need 0 < radius < outer_radius and depth > 0");
  if (s.around < 4 * s.blocks || s.radial < 3 || s.span < 2 || s.blocks < 2)
    throw std::runtime_error("cylinder grid: too few points (around >= 4 x blocks, radial >= 3, span >= 2, blocks >= 2)");
  const auto radial = geometric_distribution(s.radial, s.first_spacing / (s.outer_radius - s.radius));
  const auto starts = split_points(s.around, s.blocks, "around");
  Grid g;
  for (int b = 0; b < s.blocks; ++b) {
    Block blk;
    blk.name = fmt::format("cylinder-{}", b + 1);
    const int i0 = starts[static_cast<std::size_t>(b)];
    blk.ni = starts[static_cast<std::size_t>(b) + 1] - i0 + 1;
    blk.nj = s.radial;
    blk.nk = s.span;
    for (int k = 0; k < blk.nk; ++k)
      for (int j = 0; j < blk.nj; ++j)
        for (int i = 0; i < blk.ni; ++i) {
          const int ig = (i0 + i) % (s.around - 1);  // the last point closes the ring exactly
          const double theta = -2.0 * M_PI * ig / (s.around - 1);
          const double r = s.radius + (s.outer_radius - s.radius) * radial[static_cast<std::size_t>(j)];
          blk.points.emplace_back(s.centre[0] + r * std::cos(theta), s.centre[1] + r * std::sin(theta),
                                  s.depth * k / (s.span - 1));
        }
    blk.faces[2] = {Boundary::Wall, fmt::format("cylinder-{}", b + 1)};
    blk.faces[3] = {Boundary::FarField, ""};
    blk.faces[4] = {Boundary::Symmetry, ""};
    blk.faces[5] = {Boundary::Symmetry, ""};
    g.blocks.push_back(std::move(blk));
  }
  attach_interfaces(g);
  check_generated(g, "cylinder");
  return g;
}

Grid channel_cylinder_grid(const ChannelCylinderSpec& s) {
  const double cx = s.centre[0], cy = s.centre[1], a = s.box;
  if (!(s.radius > 0 && a > s.radius && s.depth > 0))
    throw std::runtime_error("channel-cylinder grid: need 0 < radius < box (the square's half-width) and depth > 0");
  if (!(cx - a > 0 && cy - a > 0 && cy + a < s.height && cx + a < s.length))
    throw std::runtime_error(fmt::format("channel-cylinder grid: the square of half-width box {:g} about the centre ({:g}, {:g}) must lie "
                                         "inside the {:g} x {:g} channel, clear of its walls and ends",
                                         a, cx, cy, s.length, s.height));
  if (s.quarter < 2 || s.radial < 2 || s.downstream < 2)
    throw std::runtime_error("channel-cylinder grid: quarter, radial and downstream need at least 2 cells");
  if (!(s.first_spacing > 0 && s.first_spacing * s.radial < a - s.radius))
    throw std::runtime_error("channel-cylinder grid: first_spacing must be positive and radial x first_spacing below box - radius");
  // Along each side of the square: the rays' ends, uniform in angle (-45 to 45 degrees);
  // the H blocks' cells across the gaps at about the mid-side spacing a pi / (2 quarter).
  std::vector<double> side(static_cast<std::size_t>(s.quarter) + 1);
  for (int i = 0; i <= s.quarter; ++i) side[static_cast<std::size_t>(i)] = std::tan(M_PI / 4 * (2.0 * i / s.quarter - 1.0));  // in [-1, 1]
  const double spacing = a * M_PI / (2.0 * s.quarter);
  auto cells_across = [&](double gap) { return std::max(2, static_cast<int>(std::lround(gap / spacing))); };
  auto uniform = [](double from, double to, int cells) {
    auto v = uniform_distribution(cells + 1);
    for (auto& x : v) x = from + (to - from) * x;
    return v;
  };
  std::vector<double> downstream = geometric_distribution(s.downstream + 1, spacing / (s.length - cx - a));
  for (auto& x : downstream) x = cx + a + (s.length - cx - a) * x;
  std::vector<double> mid_x, mid_y;
  for (const double t : side) mid_x.push_back(cx + a * t), mid_y.push_back(cy + a * t);
  const std::array<std::vector<double>, 3> xs = {uniform(0.0, cx - a, cells_across(cx - a)), mid_x, downstream};
  const std::array<std::vector<double>, 3> ys = {uniform(0.0, cy - a, cells_across(cy - a)), mid_y,
                                                 uniform(cy + a, s.height, cells_across(s.height - cy - a))};
  const FaceCondition symmetry{Boundary::Symmetry, ""};
  Grid g;
  auto add_layers = [&](Block& b, const std::function<Eigen::Vector2d(int, int)>& xy) {
    for (int k = 0; k < b.nk; ++k)
      for (int j = 0; j < b.nj; ++j)
        for (int i = 0; i < b.ni; ++i) {
          const Eigen::Vector2d p = xy(i, j);
          b.points.emplace_back(p.x(), p.y(), s.depth * k);
        }
    b.faces[4] = b.faces[5] = symmetry;
  };
  // The H blocks: columns upstream, beside and downstream of the square, rows below,
  // beside and above it (not the square itself).
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      if (row == 1 && col == 1) continue;
      const auto& x = xs[static_cast<std::size_t>(col)];
      const auto& y = ys[static_cast<std::size_t>(row)];
      Block b;
      b.name = fmt::format("channel-{}-{}", col + 1, row + 1);
      b.ni = static_cast<int>(x.size()), b.nj = static_cast<int>(y.size()), b.nk = 2;
      add_layers(b, [&](int i, int j) { return Eigen::Vector2d(x[static_cast<std::size_t>(i)], y[static_cast<std::size_t>(j)]); });
      if (col == 0) b.faces[0] = {Boundary::Inlet, ""};
      if (col == 2) b.faces[1] = {Boundary::Outlet, ""};
      if (row == 0) b.faces[2] = {Boundary::Wall, fmt::format("bottom-{}", col + 1)};
      if (row == 2) b.faces[3] = {Boundary::Wall, fmt::format("top-{}", col + 1)};
      g.blocks.push_back(std::move(b));
    }
  // The O: four blocks (east, north, west, south), i clockwise around (so that i, j, k is
  // right-handed), j out along straight rays from the cylinder to the square, geometric
  // from first_spacing on each ray.
  for (int q = 0; q < 4; ++q) {
    Block b;
    b.name = fmt::format("cylinder-{}", q + 1);
    b.ni = s.quarter + 1, b.nj = s.radial + 1, b.nk = 2;
    const double start = M_PI / 4 + q * M_PI / 2;  // east: from 45 degrees clockwise to -45
    std::vector<std::vector<double>> rays;
    std::vector<Eigen::Vector2d> inner, outer;
    for (int i = 0; i <= s.quarter; ++i) {
      const double theta = start - M_PI / 2 * i / s.quarter;
      const Eigen::Vector2d e(std::cos(theta), std::sin(theta));
      inner.push_back(Eigen::Vector2d(cx, cy) + s.radius * e);
      // The square's point on this ray; on the sides exactly the H blocks' points.
      const double t = side[static_cast<std::size_t>(s.quarter - i)];
      const Eigen::Vector2d out = q == 0 ? Eigen::Vector2d(cx + a, cy + a * t)
                                  : q == 1 ? Eigen::Vector2d(cx - a * t, cy + a)
                                  : q == 2 ? Eigen::Vector2d(cx - a, cy - a * t)
                                           : Eigen::Vector2d(cx + a * t, cy - a);
      outer.push_back(out);
      rays.push_back(geometric_distribution(s.radial + 1, s.first_spacing / (out - inner.back()).norm()));
    }
    add_layers(b, [&](int i, int j) {
      const auto ii = static_cast<std::size_t>(i);
      return Eigen::Vector2d(inner[ii] + rays[ii][static_cast<std::size_t>(j)] * (outer[ii] - inner[ii]));
    });
    b.faces[2] = {Boundary::Wall, fmt::format("cylinder-{}", q + 1)};
    g.blocks.push_back(std::move(b));
  }
  attach_interfaces(g);
  check_generated(g, "channel-cylinder");
  return g;
}

void naca65a004(std::vector<double>& x, std::vector<double>& z) {
  x = {0.0, 0.005, 0.0075, 0.0125, 0.025, 0.05, 0.075, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40,
       0.45, 0.50, 0.55, 0.60, 0.65, 0.70, 0.75, 0.80, 0.85, 0.90, 0.95, 1.00};
  z = {0.0,     0.00304, 0.00368, 0.00469, 0.00647, 0.00875, 0.01059, 0.01213, 0.01459,
       0.01645, 0.01788, 0.01892, 0.01962, 0.01997, 0.01996, 0.01954, 0.01868, 0.01743,
       0.01586, 0.01402, 0.01195, 0.00967, 0.00729, 0.00490, 0.00250, 0.0};  // TE 0.00009 closed to 0
}

namespace {
// The O around the section, shared by the wing (with_tip: the span to the tip, then the
// pinched sheet beyond it) and the aerofoil (one span layer between symmetry planes).
Grid section_o_grid(const WingSpec& s, bool with_tip, const char* generator) {
  for (const auto& [key, value] : {std::pair{"leading_edge_blend", s.leading_edge_blend}, std::pair{"trailing_edge_blend", s.trailing_edge_blend}})
    if (!(value >= 0 && value <= 1))
      throw std::runtime_error(fmt::format("{} grid: {} must be in [0, 1] (a fraction of the chord; 0: none)", generator, key));
  if (!(s.far_field > 1.0)) throw std::runtime_error(fmt::format("{} grid: need far_field > 1", generator));
  std::vector<double> sx = s.section_x, sz = s.section_z;
  if (sx.empty()) naca65a004(sx, sz);
  if (sx.size() != sz.size() || sx.size() < 3 || sx.front() != 0.0 || sx.back() != 1.0 ||
      !std::is_sorted(sx.begin(), sx.end()))
    throw std::runtime_error(fmt::format("{} grid: section ordinates need increasing x/c from 0 to 1, one z/c per x/c", generator));
  // Interpolate in u = sqrt(x/c): the round leading edge (z ~ sqrt(x)) becomes smooth there.
  std::vector<double> su(sx.size());
  for (std::size_t i = 0; i < sx.size(); ++i) su[i] = std::sqrt(sx[i]);
  const double tan_le = (0.25 * s.root_chord + s.semispan * std::tan(s.quarter_chord_sweep_degrees * M_PI / 180.0) -
                         0.25 * s.tip_chord) / s.semispan;

  // Chordwise: cosine clustering at both edges. Radial: geometric from the wall.
  std::vector<double> xi(static_cast<std::size_t>(s.chord_points));
  for (int i = 0; i < s.chord_points; ++i) xi[static_cast<std::size_t>(i)] = 0.5 * (1.0 - std::cos(M_PI * i / (s.chord_points - 1)));
  const int radial_points = s.near_points + s.far_points - 1;
  const double radius = s.far_field * s.root_chord;
  const auto radial = geometric_distribution(radial_points, s.first_spacing * s.root_chord / radius);
  // Spanwise: clustered towards the tip; beyond it geometric growth continuing the tip spacing.
  std::vector<double> span(static_cast<std::size_t>(s.span_points));
  for (int k = 0; k < s.span_points; ++k)
    span[static_cast<std::size_t>(k)] = s.semispan * std::tanh(s.span_clustering * k / (s.span_points - 1)) / std::tanh(s.span_clustering);
  if (s.span_clustering <= 0) span = uniform_distribution(s.span_points), std::for_each(span.begin(), span.end(), [&](double& v) { v *= s.semispan; });
  std::vector<double> stations = span;
  const double pinch_start = with_tip ? s.semispan * (1.0 - s.tip_pinch) : 2.0 * s.semispan;
  if (with_tip) {
    const double tip_spacing = span.back() - span[span.size() - 2];
    const double beyond_length = (s.span_extent - 1.0) * s.semispan;
    const auto beyond = geometric_distribution(s.beyond_points, std::min(tip_spacing / beyond_length, 0.5 / (s.beyond_points - 1)));
    for (int k = 1; k < s.beyond_points; ++k) stations.push_back(s.semispan + beyond_length * beyond[static_cast<std::size_t>(k)]);
    if (std::count_if(span.begin(), span.end(), [&](double y) { return y > pinch_start; }) < 2)
      throw std::runtime_error(fmt::format("wing grid: fewer than two spanwise stations in the tip pinch (last {:.3g} m of the span); "
                                           "raise span_points, span_clustering or tip_pinch", s.semispan - pinch_start));
  }

  // Point (side, i along that side from the leading edge, radial j, station k). Side 0 is
  // upper, 1 lower; both sides share the leading- and trailing-edge lines.
  auto point = [&](int side, int i, int j, int k) -> Eigen::Vector3d {
    const double y = stations[static_cast<std::size_t>(k)];
    const double ys = std::min(y, s.semispan);
    const double chord = s.root_chord + (s.tip_chord - s.root_chord) * ys / s.semispan;
    const double x_le = tan_le * ys;
    double pinch = 1.0;
    if (with_tip && y >= s.semispan) pinch = 0.0;
    else if (y > pinch_start) pinch = std::sqrt(std::max(0.0, 1.0 - std::pow((y - pinch_start) / (s.semispan - pinch_start), 2)));
    const double x = xi[static_cast<std::size_t>(i)];
    const double half = pinch * chord * pchip(su, sz, std::sqrt(x));
    const double sign = side == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d wall(x_le + chord * x, y, sign * half);
    const double phi = sign * M_PI * (1.0 - x);
    const Eigen::Vector3d outer(x_le + 0.5 * chord + radius * std::cos(phi), y, radius * std::sin(phi));
    // Grid lines leave the wall along the normal of the unpinched section (so the thin
    // sheet beyond the tip still fans out around its edges) and bend into the straight
    // line to the outer boundary: P(t) = W + t [(1 - b) L n + b (Q - W)], b = 1 - (1 - t)^8.
    // With u = sqrt(x/c): n ~ (-dz/du, 2u) on the upper side; (1, 0) at the trailing edge.
    const double u = std::sqrt(x), du = 1e-6;
    const double slope = (pchip(su, sz, std::min(1.0, u + du)) - pchip(su, sz, std::max(0.0, u - du))) /
                         (std::min(1.0, u + du) - std::max(0.0, u - du));
    Eigen::Vector3d normal(-slope, 0.0, sign * 2.0 * u);
    if (i == s.chord_points - 1) normal = Eigen::Vector3d::UnitX();
    normal.normalize();
    // At both edges the grid fans: the edge's own line leaves along the bisector (-x at
    // the leading edge, +x at the trailing edge), its neighbour along the wall normal,
    // which turns through about 80 degrees within the first cell (the leading-edge radius
    // is 0.1 % of the chord; the trailing edge is sharp). Left so, the edge column takes
    // the whole fan: at the leading edge the wing's entropy deficit (docs/benchmarks.md),
    // at the trailing edge cells 40-50 times their neighbours'. A blend turns the lines'
    // angle from the bisector's to the normal's linearly in sqrt(distance from the edge /
    // c), about linearly in the column index under the cosine clustering, over the
    // blend's fraction of the chord: the fan is shared by a few columns, more as the grid
    // is refined. (Blending the directions as vectors left the lines next to the edge
    // nearly parallel: slivers of aspect ratio 1e4 in the sheet beyond the tip.)
    auto turn = [&](double distance, double blend, double bisector) {
      if (blend <= 0 || distance <= 0) return;
      const double w = std::max(0.0, 1.0 - std::sqrt(distance / blend));
      double angle = std::atan2(normal.z(), normal.x());
      if (bisector > 0 && angle < 0) angle += 2 * M_PI;  // the upper side near the leading edge: towards +pi
      angle = (1.0 - w) * angle + w * bisector;
      normal = Eigen::Vector3d(std::cos(angle), 0.0, std::sin(angle));
    };
    turn(x, s.leading_edge_blend, sign * M_PI);
    turn(1.0 - x, s.trailing_edge_blend, 0.0);
    const double t = radial[static_cast<std::size_t>(j)], length = (outer - wall).norm();
    const double b = 1.0 - std::pow(1.0 - t, 8);
    return wall + t * ((1.0 - b) * length * normal + b * (outer - wall));
  };
  Grid g;
  const int nk_wing = s.span_points, nk_all = static_cast<int>(stations.size());
  for (int side = 0; side < 2; ++side)
    for (int radial_part = 0; radial_part < 2; ++radial_part)
      for (int span_part = 0; span_part < (with_tip ? 2 : 1); ++span_part) {
        Block b;
        b.name = fmt::format("{}-{}", side == 0 ? "upper" : "lower", radial_part == 0 ? "near" : "far");
        if (with_tip) b.name += span_part == 0 ? "-wing" : "-beyond";
        const int j0 = radial_part == 0 ? 0 : s.near_points - 1, j1 = radial_part == 0 ? s.near_points - 1 : radial_points - 1;
        const int k0 = span_part == 0 ? 0 : nk_wing - 1, k1 = span_part == 0 ? nk_wing - 1 : nk_all - 1;
        b.ni = s.chord_points;
        b.nj = j1 - j0 + 1;
        b.nk = k1 - k0 + 1;
        // i runs so that (i, j, k) is right-handed: upper surface trailing to leading edge,
        // lower surface leading to trailing edge.
        for (int k = k0; k <= k1; ++k)
          for (int j = j0; j <= j1; ++j)
            for (int i = 0; i < s.chord_points; ++i)
              b.points.push_back(point(side, side == 0 ? s.chord_points - 1 - i : i, j, k));
        if (radial_part == 1) b.faces[3] = {Boundary::FarField, ""};
        if (radial_part == 0 && span_part == 0) b.faces[2] = {Boundary::Wall, side == 0 ? "upper" : "lower"};
        if (span_part == 0) b.faces[4] = {Boundary::Symmetry, ""};  // the wall the wing is mounted on
        if (span_part == 1) b.faces[5] = {Boundary::FarField, ""};
        if (!with_tip) b.faces[5] = {Boundary::Symmetry, ""};
        g.blocks.push_back(std::move(b));
      }
  attach_interfaces(g);
  check_generated(g, generator);
  return g;
}
}  // namespace

Grid swept_wing_grid(const WingSpec& s) {
  if (!(s.root_chord > 0 && s.tip_chord > 0 && s.semispan > 0)) throw std::runtime_error("wing grid: chords and semispan must be positive");
  if (s.chord_points < 5 || s.near_points < 3 || s.far_points < 2 || s.span_points < 4 || s.beyond_points < 2)
    throw std::runtime_error("wing grid: too few points (chord >= 5, near >= 3, far >= 2, span >= 4, beyond >= 2)");
  if (!(s.span_extent > 1.0 && s.tip_pinch > 0 && s.tip_pinch < 0.5))
    throw std::runtime_error("wing grid: need span_extent > 1 and 0 < tip_pinch < 0.5");
  return section_o_grid(s, true, "wing");
}

Grid airfoil_grid(const AirfoilSpec& a) {
  if (!(a.chord > 0 && a.depth > 0)) throw std::runtime_error("airfoil grid: chord and depth must be positive");
  if (a.chord_points < 5 || a.near_points < 3 || a.far_points < 2)
    throw std::runtime_error("airfoil grid: too few points (chord >= 5, near >= 3, far >= 2)");
  WingSpec s;
  s.root_chord = s.tip_chord = a.chord, s.semispan = a.depth, s.quarter_chord_sweep_degrees = 0.0;
  s.section_x = a.section_x, s.section_z = a.section_z;
  s.chord_points = a.chord_points, s.near_points = a.near_points, s.far_points = a.far_points;
  s.span_points = 2, s.span_clustering = 0.0;
  s.first_spacing = a.first_spacing, s.far_field = a.far_field;
  s.leading_edge_blend = a.leading_edge_blend, s.trailing_edge_blend = a.trailing_edge_blend;
  return section_o_grid(s, false, "airfoil");
}

void naca_section(const std::string& digits, std::vector<double>& x, std::vector<double>& z) {
  if (digits.size() != 4 || digits.rfind("00", 0) != 0 || !std::isdigit(static_cast<unsigned char>(digits[2])) ||
      !std::isdigit(static_cast<unsigned char>(digits[3])) || digits == "0000")
    throw std::runtime_error(fmt::format("'{}' is not a symmetric NACA four-digit section (00tt, e.g. 0012)", digits));
  naca_four_digit(std::stoi(digits.substr(2)) / 100.0, 201, x, z);
}

void naca_four_digit(double t, int points, std::vector<double>& x, std::vector<double>& z) {
  if (!(t > 0 && t < 0.5) || points < 3) throw std::runtime_error("naca_four_digit: need 0 < thickness < 0.5 and points >= 3");
  auto half = [&](double xc) {  // Abbott & von Doenhoff eq. 6.2, open trailing edge at x/c = 1
    return 5 * t * (0.2969 * std::sqrt(xc) - 0.1260 * xc - 0.3516 * xc * xc + 0.2843 * xc * xc * xc - 0.1015 * xc * xc * xc * xc);
  };
  double lo = 1.0, hi = 1.1;  // its zero beyond x/c = 1, by bisection (1.00893 for any t)
  for (int k = 0; k < 200; ++k) (half(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  const double end = 0.5 * (lo + hi);
  x.resize(static_cast<std::size_t>(points)), z.resize(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    const double xi = 0.5 * (1 - std::cos(M_PI * i / (points - 1)));
    x[static_cast<std::size_t>(i)] = xi;
    z[static_cast<std::size_t>(i)] = i == points - 1 ? 0.0 : half(xi * end) / end;
  }
}

namespace {
std::array<FaceCondition, kFaces> read_faces(const CaseNode& n) {
  std::array<FaceCondition, kFaces> faces{};
  if (!n.has("faces")) return faces;
  const CaseNode f = n.child("faces");
  for (const auto& key : f.keys()) {
    const int face = face_from_name(key);
    if (face < 0) f.fail(key, "not a face (i-min, i-max, j-min, j-max, k-min, k-max)");
    std::string value = f.get_string(key), patch;
    if (const auto colon = value.find(':'); colon != std::string::npos) {
      patch = value.substr(colon + 1);
      value = value.substr(0, colon);
    }
    try {
      faces[static_cast<std::size_t>(face)] = {boundary_from_name(value), patch};
    } catch (const std::exception& e) {
      f.fail(key, e.what());
    }
    if (faces[static_cast<std::size_t>(face)].kind == Boundary::Wall && patch.empty())
      f.fail(key, "a wall needs a patch name: wall:<name>");
  }
  return faces;
}

template <std::size_t N, typename T>
std::array<T, N> fixed_list(const CaseNode& n, const std::string& key, std::array<T, N> fallback) {
  if (!n.has(key)) return fallback;
  const auto v = n.get_double_list(key);
  if (v.size() != N) n.fail(key, fmt::format("needs {} values", N));
  std::array<T, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = static_cast<T>(v[i]);
    if constexpr (std::is_integral_v<T>)
      if (static_cast<double>(out[i]) != v[i]) n.fail(key, "needs whole numbers");
  }
  return out;
}
}  // namespace

WingSpec wing_level(const std::string& level) {
  // Grid levels for the AGARD 445.6 runs (docs/agard.md): coarse for CI and the README's
  // default run, medium and fine about the seed's grids I (330 000 points, 120 x 40 on the
  // wing) and II (800 000 points, 200 x 60), xcoarse (coarse halved) the fourth level of
  // the grid study. Keys given beside `level` override it.
  WingSpec s;
  if (level == "xcoarse") {
    s.chord_points = 16, s.near_points = 8, s.far_points = 5, s.span_points = 11, s.beyond_points = 4;
    s.first_spacing = 0.004;
  } else if (level == "coarse") {
    s.chord_points = 31, s.near_points = 15, s.far_points = 9, s.span_points = 21, s.beyond_points = 7;
  } else if (level == "medium") {
    s.chord_points = 61, s.near_points = 33, s.far_points = 17, s.span_points = 41, s.beyond_points = 13;
    s.first_spacing = 0.001;
  } else if (level == "fine") {
    s.chord_points = 101, s.near_points = 39, s.far_points = 19, s.span_points = 61, s.beyond_points = 13;
    s.first_spacing = 0.0005;
  } else if (level != "default") {
    throw std::runtime_error(fmt::format("wing grid: no level '{}' (xcoarse, coarse, medium, fine, default)", level));
  }
  return s;
}

Grid grid_from_case(const CaseNode& n) {
  try {
    if (n.has("plot3d")) {
      n.reject_unknown_keys({"plot3d", "format", "connectivity"});
      const auto format = n.get_choice("format", {"binary", "ascii"}, "binary") == "binary" ? Plot3dFormat::Binary
                                                                                           : Plot3dFormat::Ascii;
      auto resolve = [&](const std::string& f) { return n.resolve_path(f); };
      Grid g = read_plot3d(resolve(n.get_string("plot3d")), format);
      if (!n.has("connectivity")) n.fail("connectivity", "a Plot3D grid needs its connectivity/boundary file");
      read_connectivity(g, resolve(n.get_string("connectivity")), default_tolerance(g));
      check_volumes(g);
      return g;
    }
    const std::string kind = n.get_choice("generator", {"box", "nozzle", "cylinder", "channel-cylinder", "wing", "airfoil"}, "box");
    if (kind == "box") {
      n.reject_unknown_keys({"generator", "origin", "lengths", "points", "clustering", "skew", "blocks", "faces"});
      BoxSpec s;
      s.origin = fixed_list<3>(n, "origin", s.origin);
      s.lengths = fixed_list<3>(n, "lengths", s.lengths);
      s.points = fixed_list<3>(n, "points", s.points);
      s.clustering = fixed_list<3>(n, "clustering", s.clustering);
      s.blocks = fixed_list<3>(n, "blocks", s.blocks);
      s.skew_degrees = n.get_double("skew", 0.0);
      s.faces = read_faces(n);
      return box_grid(s);
    }
    if (kind == "nozzle") {
      n.reject_unknown_keys({"generator", "x", "height", "depth", "points", "clustering", "blocks", "faces"});
      NozzleSpec s;
      s.x = n.get_double_list("x");
      s.height = n.get_double_list("height");
      if (s.x.size() < 2) n.fail("x", "needs at least two stations");
      for (std::size_t k = 1; k < s.x.size(); ++k)
        if (!(s.x[k] > s.x[k - 1])) n.fail("x", fmt::format("stations must increase (station {} is {:g}, the one before {:g})", k + 1, s.x[k], s.x[k - 1]));
      if (s.height.size() != s.x.size()) n.fail("height", fmt::format("needs one value per station of x ({}), has {}", s.x.size(), s.height.size()));
      for (std::size_t k = 0; k < s.height.size(); ++k)
        if (!(s.height[k] > 0)) n.fail("height", fmt::format("must be positive (station {}: {:g})", k + 1, s.height[k]));
      s.depth = n.get_double("depth", s.depth);
      if (!(s.depth > 0)) n.fail("depth", "must be positive");
      s.points = fixed_list<3>(n, "points", s.points);
      s.clustering = fixed_list<3>(n, "clustering", s.clustering);
      s.blocks = fixed_list<3>(n, "blocks", s.blocks);
      s.faces = read_faces(n);
      return nozzle_grid(s);
    }
    if (kind == "cylinder") {
      n.reject_unknown_keys({"generator", "radius", "outer_radius", "depth", "centre", "around", "radial", "span", "blocks",
                             "first_spacing"});
      CylinderSpec s;
      s.radius = n.get_double("radius", s.radius);
      s.outer_radius = n.get_double("outer_radius", s.outer_radius);
      s.depth = n.get_double("depth", s.depth);
      s.centre = fixed_list<2>(n, "centre", s.centre);
      s.around = static_cast<int>(n.get_int("around", s.around));
      s.radial = static_cast<int>(n.get_int("radial", s.radial));
      s.span = static_cast<int>(n.get_int("span", s.span));
      s.blocks = static_cast<int>(n.get_int("blocks", s.blocks));
      s.first_spacing = n.get_double("first_spacing", s.first_spacing);
      return cylinder_o_grid(s);
    }
    if (kind == "channel-cylinder") {
      n.reject_unknown_keys({"generator", "length", "height", "depth", "radius", "box", "centre", "quarter", "radial", "downstream",
                             "first_spacing"});
      ChannelCylinderSpec s;
      s.length = n.get_double("length", s.length);
      s.height = n.get_double("height", s.height);
      s.depth = n.get_double("depth", s.depth);
      s.radius = n.get_double("radius", s.radius);
      s.box = n.get_double("box", s.box);
      s.centre = fixed_list<2>(n, "centre", s.centre);
      s.quarter = static_cast<int>(n.get_int("quarter", s.quarter));
      s.radial = static_cast<int>(n.get_int("radial", s.radial));
      s.downstream = static_cast<int>(n.get_int("downstream", s.downstream));
      s.first_spacing = n.get_double("first_spacing", s.first_spacing);
      return channel_cylinder_grid(s);
    }
    auto read_section = [&](std::vector<double>& x, std::vector<double>& z) {
      if (!n.has("section")) return;
      const CaseNode sec = n.child("section");
      sec.reject_unknown_keys({"x", "z", "naca"});
      if (sec.has("naca")) {  // "0012": a symmetric four-digit section, sharp trailing edge
        if (sec.has("x") || sec.has("z")) sec.fail("naca", "give either naca or the x and z ordinates, not both");
        try {
          naca_section(sec.get_string("naca"), x, z);
        } catch (const std::runtime_error& e) {
          sec.fail("naca", e.what());
        }
        return;
      }
      x = sec.get_double_list("x");
      z = sec.get_double_list("z");
    };
    if (kind == "airfoil") {
      n.reject_unknown_keys({"generator", "chord", "depth", "section", "chord_points", "near_points", "far_points", "first_spacing",
                             "far_field", "leading_edge_blend", "trailing_edge_blend"});
      AirfoilSpec s;
      s.chord = n.get_double("chord", s.chord);
      s.depth = n.get_double("depth", s.depth);
      read_section(s.section_x, s.section_z);
      s.chord_points = static_cast<int>(n.get_int("chord_points", s.chord_points));
      s.near_points = static_cast<int>(n.get_int("near_points", s.near_points));
      s.far_points = static_cast<int>(n.get_int("far_points", s.far_points));
      s.first_spacing = n.get_double("first_spacing", s.first_spacing);
      s.far_field = n.get_double("far_field", s.far_field);
      s.leading_edge_blend = n.get_double("leading_edge_blend", s.leading_edge_blend);
      s.trailing_edge_blend = n.get_double("trailing_edge_blend", s.trailing_edge_blend);
      return airfoil_grid(s);
    }
    n.reject_unknown_keys({"generator", "root_chord", "tip_chord", "semispan", "quarter_chord_sweep", "section", "chord_points",
                           "near_points", "far_points", "span_points", "beyond_points", "first_spacing", "far_field",
                           "span_extent", "span_clustering", "tip_pinch", "leading_edge_blend", "trailing_edge_blend", "level"});
    WingSpec s = wing_level(n.get_choice("level", {"default", "xcoarse", "coarse", "medium", "fine"}, "default"));
    s.root_chord = n.get_double("root_chord", s.root_chord);
    s.tip_chord = n.get_double("tip_chord", s.tip_chord);
    s.semispan = n.get_double("semispan", s.semispan);
    s.quarter_chord_sweep_degrees = n.get_double("quarter_chord_sweep", s.quarter_chord_sweep_degrees);
    read_section(s.section_x, s.section_z);
    s.chord_points = static_cast<int>(n.get_int("chord_points", s.chord_points));
    s.near_points = static_cast<int>(n.get_int("near_points", s.near_points));
    s.far_points = static_cast<int>(n.get_int("far_points", s.far_points));
    s.span_points = static_cast<int>(n.get_int("span_points", s.span_points));
    s.beyond_points = static_cast<int>(n.get_int("beyond_points", s.beyond_points));
    s.first_spacing = n.get_double("first_spacing", s.first_spacing);
    s.far_field = n.get_double("far_field", s.far_field);
    s.span_extent = n.get_double("span_extent", s.span_extent);
    s.span_clustering = n.get_double("span_clustering", s.span_clustering);
    s.tip_pinch = n.get_double("tip_pinch", s.tip_pinch);
    s.leading_edge_blend = n.get_double("leading_edge_blend", s.leading_edge_blend);
    s.trailing_edge_blend = n.get_double("trailing_edge_blend", s.trailing_edge_blend);
    return swept_wing_grid(s);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(fmt::format("{}: {}: {}", n.file(), n.path(), e.what()));
  }
}

}  // namespace partita::grid
