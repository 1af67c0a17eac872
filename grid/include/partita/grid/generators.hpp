#pragma once
// Grid generators for the project's cases. Each checks its own output (positive cell
// volumes, point-matched interfaces found, every face with a condition) before returning.
#include <array>
#include <string>
#include <vector>

#include "partita/grid/grid.hpp"

namespace partita {
class CaseNode;
}

namespace partita::grid {

// Point distributions on [0, 1], n points.
std::vector<double> uniform_distribution(int n);
// Clustered at both ends: 0.5 (1 + tanh(delta (eta - 1/2)) / tanh(delta / 2)); delta = 0 is uniform.
std::vector<double> two_sided_tanh(int n, double delta);
// Geometric growth from `first` (fraction of the length) at s = 0.
std::vector<double> geometric_distribution(int n, double first);

// Box / cavity / channel: lengths along x, y, z from `origin`, points per axis, two-sided
// tanh clustering per axis, an optional skew (x += y tan(skew)) for non-orthogonal grids,
// and a split into blocks per axis (points shared on the cuts, which become interfaces).
struct BoxSpec {
  std::array<double, 3> origin{0, 0, 0}, lengths{1, 1, 1};
  std::array<int, 3> points{17, 17, 2};
  std::array<double, 3> clustering{0, 0, 0};
  double skew_degrees = 0.0;
  std::array<int, 3> blocks{1, 1, 1};
  std::array<FaceCondition, kFaces> faces{};  // conditions of the outer box faces
};
Grid box_grid(const BoxSpec& spec);

// A straight channel of varying height (a quasi-1-D nozzle): the box from x.front() to
// x.back() along x, centred on y = 0, `depth` deep in z, each point's y scaled by the
// height at its x, interpolated linearly between the stations. Its area is height x depth.
struct NozzleSpec {
  std::vector<double> x, height;  // stations along the axis (increasing) and the height there
  double depth = 0.1;
  std::array<int, 3> points{101, 2, 2};
  std::array<double, 3> clustering{0, 0, 0};
  std::array<int, 3> blocks{1, 1, 1};
  std::array<FaceCondition, kFaces> faces{};
};
Grid nozzle_grid(const NozzleSpec& spec);
// The height of a nozzle at x (linear between the stations; the end values outside).
double nozzle_height(const NozzleSpec& spec, double x);

// Circular-cylinder O-grid, one layer of cells thick in z (2-D cases) or more: i around
// (clockwise, so that i, j, k is right-handed), j radially out with geometric growth
// from `first_spacing`, k along z; split into `blocks` sectors. Wall patch "cylinder".
struct CylinderSpec {
  double radius = 0.5, outer_radius = 15.0, depth = 0.1;
  std::array<double, 2> centre{0, 0};
  int around = 129, radial = 65, span = 2, blocks = 4;
  double first_spacing = 0.005;  // absolute
};
Grid cylinder_o_grid(const CylinderSpec& spec);

// A circular cylinder in a straight channel (Schäfer & Turek 1996's benchmark geometry by
// default: a 2.2 x 0.41 channel, a cylinder of diameter 0.1 at (0.2, 0.2)), twelve blocks:
// an O of four blocks from the cylinder to a square of half-width `box` about its centre
// (straight rays from the centre, uniform in angle, `quarter` cells per quarter, `radial`
// cells with geometric growth from `first_spacing`), and eight H blocks around the square
// filling the channel (their cells along the square's sides as the square's; across, as
// near the square's mid-side spacing; downstream `downstream` cells growing from it).
// Faces: inlet at x = 0 (three patches), outlet at x = length, walls "bottom-1..3" and
// "top-1..3", the cylinder "cylinder-1..4", symmetry at z = 0 and depth.
struct ChannelCylinderSpec {
  // The square's corners, where the O's cells are most skewed (41 degrees), lie in the near
  // wake: a square of half-width 0.15 (1.5 D) rather than 0.1 brought the Re-100 lift
  // amplitude from +15 % to +4 % of the published value at about the same cell count.
  double length = 2.2, height = 0.41, depth = 0.1, radius = 0.05, box = 0.15;
  std::array<double, 2> centre{0.2, 0.2};
  int quarter = 24, radial = 24, downstream = 64;
  double first_spacing = 0.002;  // absolute, at the cylinder
};
Grid channel_cylinder_grid(const ChannelCylinderSpec& spec);

// Thin swept wing with a wall-mounted root (y = 0): an O-H grid, eight blocks
// {upper, lower} x {near, far} x {wing span, beyond the tip}. Near the wing the grid is an
// O around the section; beyond the tip the grid surfaces continue with the section
// thickness pinched to zero (an elliptic pinch over the last `tip_pinch` of the span), so
// the wall patches "upper" and "lower" are structured chordwise x spanwise.
struct WingSpec {
  double root_chord = 0.5587, tip_chord = 0.3682, semispan = 0.762;
  double quarter_chord_sweep_degrees = 45.0;
  // Half-thickness ordinates z/c against x/c (symmetric section), from x/c = 0 to 1.
  std::vector<double> section_x, section_z;
  int chord_points = 25;    // per surface, leading to trailing edge
  int near_points = 13;     // radial points of the near (O) blocks
  int far_points = 9;       // radial points of the far blocks (sharing one with near)
  int span_points = 17;     // root to tip
  int beyond_points = 7;    // tip to the outer spanwise boundary (sharing one)
  double first_spacing = 0.002;   // wall-normal first spacing / root chord
  double far_field = 10.0;        // outer radius / root chord
  double span_extent = 2.0;       // outer spanwise boundary / semispan
  double span_clustering = 2.0;   // tanh clustering towards the tip
  double tip_pinch = 0.02;        // fraction of the semispan over which the thickness pinches to 0
  // Grid lines near the leading edge leave along a blend of the wall normal and the line to
  // the outer boundary, weight exp(-(x/c) / leading_edge_blend); 0: the wall normal alone.
  // Near the trailing edge likewise, weight exp(-(1 - x/c) / trailing_edge_blend).
  double leading_edge_blend = 0.0, trailing_edge_blend = 0.0;
};
// The AGARD runs' grid levels (docs/agard.md): "xcoarse", "coarse", "medium", "fine", or
// "default" (WingSpec's own). Throws naming the level if there is no such.
WingSpec wing_level(const std::string& level);
// NACA 65A004 ordinates (AGARD-R-765), trailing edge closed.
void naca65a004(std::vector<double>& x, std::vector<double>& z);
Grid swept_wing_grid(const WingSpec& spec);

// Two-dimensional aerofoil: the wing grid's O around one section, one cell layer of
// `depth` between two symmetry planes (y = 0 and y = depth), no tip: four blocks
// {upper, lower} x {near, far}, wall patches "upper" and "lower", far field a circle of
// radius far_field x chord about the mid-chord.
struct AirfoilSpec {
  double chord = 1.0, depth = 0.1;
  std::vector<double> section_x, section_z;  // as WingSpec's; empty: NACA 65A004
  int chord_points = 65, near_points = 33, far_points = 17;
  double first_spacing = 0.002;  // / chord
  double far_field = 50.0;       // / chord
  double leading_edge_blend = 0.0, trailing_edge_blend = 0.04;  // as WingSpec's
};
Grid airfoil_grid(const AirfoilSpec& spec);
// Symmetric NACA four-digit section of thickness t (0.12 for NACA 0012) with the sharp
// trailing edge of Vassberg & Jameson (2010): the standard polynomial carried on to its
// zero near x/c = 1.0089 and the chord rescaled to 1. `points` per surface, cosine spaced.
void naca_four_digit(double thickness, int points, std::vector<double>& x, std::vector<double>& z);
// The same from its designation "00tt" (201 points); throws naming it if it is not one.
void naca_section(const std::string& digits, std::vector<double>& x, std::vector<double>& z);

// Verifies a generated grid: conditions, interfaces, positive volumes (throws naming
// block and cell).
void check_generated(const Grid& grid, const std::string& generator);

// A grid from a case-file section `grid:` — {generator: box|cylinder|wing|airfoil, ...} or
// {plot3d: FILE, format: binary|ascii, connectivity: FILE}; docs/case-file.md.
Grid grid_from_case(const CaseNode& section);

}  // namespace partita::grid
