#pragma once
// Discretization pieces shared by every transport equation of both flow solvers (the
// incompressible FlowSolver and the compressible GasSolver): the Gauss gradient, the
// orthogonal part of a face's diffusion coefficient, the van Leer limited face value, and
// the assembly of convection and diffusion of one cell-centred scalar into an LduMatrix.
#include <Eigen/Dense>

#include <cmath>
#include <vector>

#include "partita/fluid/fv_mesh.hpp"
#include "partita/fluid/ldu.hpp"

namespace partita::fluid {

// The convected face value (Central: linear interpolation, unbounded; Hybrid: central
// below a cell Peclet number of 2, upwind above) and the momentum interpolation of the
// face fluxes.
enum class Convection { Upwind, Hybrid, VanLeer, Central };
enum class Interpolation { RhieChow, TimeStepIndependent };

// Gauss gradient: the sum over a cell's faces of the linearly interpolated value times
// the outward area, over the geometric volume (seed eq. 3-53's metric form).
void gauss_gradient(const FvMesh& mesh, const std::vector<double>& phi, const std::vector<double>& boundary,
                    std::vector<Eigen::Vector3d>& g);

// |S|^2 / (S . d): the orthogonal part of the face's diffusion coefficient (METHOD.md §1;
// the rest, S - k d, is the non-orthogonal part kept in the source).
inline double orthogonal_coefficient(const Eigen::Vector3d& S, const Eigen::Vector3d& d) { return S.squaredNorm() / S.dot(d); }

inline double van_leer(double r) { return (r + std::abs(r)) / (1.0 + std::abs(r)); }

// phi_f - phi_C of the bounded second-order (van Leer TVD) face value, from the upwind
// cell C, the downwind cell D and C's gradient; d_CD points from C to D. The ratio r is
// the one for unstructured grids (Darwish & Moukalled 2003): r = 2 grad_C . d / (phi_D -
// phi_C) - 1.
inline double van_leer_correction(double phi_C, double phi_D, const Eigen::Vector3d& grad_C, const Eigen::Vector3d& d_CD) {
  const double delta = phi_D - phi_C;
  if (std::abs(delta) <= 1e-300) return 0.0;
  const double r = 2.0 * grad_C.dot(d_CD) / delta - 1.0;
  return 0.5 * van_leer(r) * delta;
}

// Convection by the face mass fluxes m (interior faces, owner to neighbour) and diffusion
// with face coefficients gamma (none if empty) into A: upwind, and the orthogonal part of
// the diffusion (seed eq. 3-57's a_nb). One matrix serves every component of a vector.
// Conservative: sum_f m_f phi_f, a_P = sum a_nb + net outflow. Convective: sum_f m_f
// (phi_f - phi_P), the same less phi_P times the continuity residual, a_P = sum a_nb
// (the cell value a weighted mean of its upwind neighbours while continuity is not yet
// met, and the conservative answer once it is).
enum class ConvectionForm { Conservative, Convective };
void add_upwind_convection_diffusion(const FvMesh& mesh, const std::vector<double>& m, const std::vector<double>& gamma,
                                     LduMatrix& A, ConvectionForm form = ConvectionForm::Conservative);
// The deferred parts of the same terms for one scalar phi, into its source: the face
// value of `scheme` minus the upwind one, and the non-orthogonal part of the diffusion
// with the interpolated gradient. Boundary faces are the equation's business.
void add_deferred_corrections(const FvMesh& mesh, const std::vector<double>& m, const std::vector<double>& gamma,
                              const std::vector<double>& phi, const std::vector<Eigen::Vector3d>& grad, Convection scheme,
                              std::vector<double>& source);

// An empty system on the mesh's addressing (cell-parallel products and block DILU).
inline void reset_matrix(const FvMesh& mesh, LduMatrix& A) {
  A.owner = &mesh.owner;
  A.neighbour = &mesh.neighbour;
  A.cell_faces = &mesh.cell_faces;
  A.resize(mesh.cells(), mesh.faces());
  A.zero();
}

// A loop over n independent items (cells or faces), on the solver's threads when large.
template <typename Body>
void parallel_for(std::size_t n, Body body) {
#pragma omp parallel for schedule(static) if (n >= kParallelCells)
  for (std::size_t i = 0; i < n; ++i) body(i);
}

// The cell-parallel form of a loop over the interior faces that adds each face's terms to
// its owner and its neighbour: every cell gathers its faces in ascending order
// (CellFaces), the order the face loop visited them, so its sums are the face loop's bit
// for bit on any number of threads. as_neighbour(f, s) and as_owner(f, s) add face f's
// terms to the cell's running sum s.
template <typename AsNeighbour, typename AsOwner>
void gather_faces(const FvMesh& mesh, std::vector<double>& cell, AsNeighbour as_neighbour, AsOwner as_owner) {
  const std::size_t N = mesh.cells();
#pragma omp parallel for schedule(static) if (N >= kParallelCells)
  for (std::size_t c = 0; c < N; ++c) {
    double s = cell[c];
    mesh.cell_faces.for_faces(c, [&](std::size_t f) { as_neighbour(f, s); }, [&](std::size_t f) { as_owner(f, s); });
    cell[c] = s;
  }
}

// Linear interpolation of a cell field to interior face f.
inline double interpolate(const FvMesh& mesh, const std::vector<double>& q, std::size_t f) {
  return mesh.weight[f] * q[static_cast<std::size_t>(mesh.owner[f])] +
         (1 - mesh.weight[f]) * q[static_cast<std::size_t>(mesh.neighbour[f])];
}
inline Eigen::Vector3d interpolate(const FvMesh& mesh, const std::vector<Eigen::Vector3d>& q, std::size_t f) {
  return mesh.weight[f] * q[static_cast<std::size_t>(mesh.owner[f])] +
         (1 - mesh.weight[f]) * q[static_cast<std::size_t>(mesh.neighbour[f])];
}

}  // namespace partita::fluid
