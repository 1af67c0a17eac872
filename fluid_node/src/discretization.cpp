#include "partita/fluid/discretization.hpp"

#include <algorithm>

namespace partita::fluid {

void gauss_gradient(const FvMesh& mesh, const std::vector<double>& phi, const std::vector<double>& boundary,
                    std::vector<Eigen::Vector3d>& g) {
  const std::size_t N = mesh.cells();
  g.resize(N);
  auto face_value = [&](std::size_t f) {
    return mesh.weight[f] * phi[static_cast<std::size_t>(mesh.owner[f])] +
           (1 - mesh.weight[f]) * phi[static_cast<std::size_t>(mesh.neighbour[f])];
  };
#pragma omp parallel for schedule(static) if (N >= kParallelCells)
  for (std::size_t c = 0; c < N; ++c) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    mesh.cell_faces.for_faces(
        c, [&](std::size_t f) { s -= face_value(f) * mesh.area[f]; }, [&](std::size_t f) { s += face_value(f) * mesh.area[f]; });
    mesh.cell_faces.for_boundary_faces(c, [&](std::size_t f) { s += boundary[f] * mesh.boundary_area[f]; });
    g[c] = s / mesh.volume[c];
  }
}

void add_upwind_convection_diffusion(const FvMesh& mesh, const std::vector<double>& m, const std::vector<double>& gamma,
                                     LduMatrix& A, ConvectionForm form) {
  const bool diffusion = !gamma.empty(), convective = form == ConvectionForm::Convective;
  auto D = [&](std::size_t f) { return diffusion ? gamma[f] * orthogonal_coefficient(mesh.area[f], mesh.delta[f]) : 0.0; };
  parallel_for(mesh.faces(), [&](std::size_t f) {
    const double mf = m[f], d = D(f);
    A.upper[f] += std::min(mf, 0.0) - d;
    A.lower[f] += std::min(-mf, 0.0) - d;
  });
  gather_faces(
      mesh, A.diag, [&](std::size_t f, double& s) { s += (convective ? std::max(m[f], 0.0) : std::max(-m[f], 0.0)) + D(f); },
      [&](std::size_t f, double& s) { s += (convective ? std::max(-m[f], 0.0) : std::max(m[f], 0.0)) + D(f); });
}

void add_deferred_corrections(const FvMesh& mesh, const std::vector<double>& m, const std::vector<double>& gamma,
                              const std::vector<double>& phi, const std::vector<Eigen::Vector3d>& grad, Convection scheme,
                              std::vector<double>& source) {
  const bool diffusion = !gamma.empty(), bounded = scheme != Convection::Upwind;
  // Each face's two terms first (face-parallel), then gathered by the cells.
  thread_local std::vector<double> tl_convection, tl_diffusion;  // kept between calls; used through references
  auto& convection = tl_convection;
  auto& nonorth = tl_diffusion;
  convection.resize(mesh.faces());
  nonorth.resize(mesh.faces());
  parallel_for(mesh.faces(), [&](std::size_t f) {
    const auto o = static_cast<std::size_t>(mesh.owner[f]), n = static_cast<std::size_t>(mesh.neighbour[f]);
    const double mf = m[f];
    if (bounded && mf != 0.0) {
      const bool from_owner = mf > 0;
      const std::size_t C = from_owner ? o : n, D = from_owner ? n : o;
      if (scheme == Convection::VanLeer) {
        const Eigen::Vector3d dCD = from_owner ? mesh.delta[f] : Eigen::Vector3d(-mesh.delta[f]);
        convection[f] = mf * van_leer_correction(phi[C], phi[D], grad[C], dCD);
      } else {
        // Central: the linear face value; hybrid: central where the cell Peclet number
        // |m| / D is below 2 (where it cannot oscillate), upwind elsewhere (Spalding 1972).
        const double Df = diffusion ? gamma[f] * orthogonal_coefficient(mesh.area[f], mesh.delta[f]) : 0.0;
        const bool central = scheme == Convection::Central || std::abs(mf) < 2.0 * Df;
        convection[f] = central ? mf * (interpolate(mesh, phi, f) - phi[C]) : 0.0;
      }
    }
    if (diffusion) {
      const Eigen::Vector3d& S = mesh.area[f];
      const double k = orthogonal_coefficient(S, mesh.delta[f]);
      nonorth[f] = gamma[f] * (S - k * mesh.delta[f]).dot(interpolate(mesh, grad, f));
    }
  });
  gather_faces(
      mesh, source,
      [&](std::size_t f, double& s) {
        if (bounded && m[f] != 0.0) s += convection[f];
        if (diffusion) s -= nonorth[f];
      },
      [&](std::size_t f, double& s) {
        if (bounded && m[f] != 0.0) s -= convection[f];
        if (diffusion) s += nonorth[f];
      });
}

}  // namespace partita::fluid
