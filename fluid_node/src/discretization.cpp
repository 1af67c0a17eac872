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
  for (std::size_t f = 0; f < mesh.faces(); ++f) {
    const auto o = static_cast<std::size_t>(mesh.owner[f]), n = static_cast<std::size_t>(mesh.neighbour[f]);
    const double mf = m[f];
    const double D = diffusion ? gamma[f] * orthogonal_coefficient(mesh.area[f], mesh.delta[f]) : 0.0;
    A.diag[o] += (convective ? std::max(-mf, 0.0) : std::max(mf, 0.0)) + D;
    A.upper[f] += std::min(mf, 0.0) - D;
    A.diag[n] += (convective ? std::max(mf, 0.0) : std::max(-mf, 0.0)) + D;
    A.lower[f] += std::min(-mf, 0.0) - D;
  }
}

void add_deferred_corrections(const FvMesh& mesh, const std::vector<double>& m, const std::vector<double>& gamma,
                              const std::vector<double>& phi, const std::vector<Eigen::Vector3d>& grad, bool bounded,
                              std::vector<double>& source) {
  const bool diffusion = !gamma.empty();
  for (std::size_t f = 0; f < mesh.faces(); ++f) {
    const auto o = static_cast<std::size_t>(mesh.owner[f]), n = static_cast<std::size_t>(mesh.neighbour[f]);
    const double mf = m[f];
    if (bounded && mf != 0.0) {
      const bool from_owner = mf > 0;
      const std::size_t C = from_owner ? o : n, D = from_owner ? n : o;
      const Eigen::Vector3d dCD = from_owner ? mesh.delta[f] : Eigen::Vector3d(-mesh.delta[f]);
      const double correction = mf * van_leer_correction(phi[C], phi[D], grad[C], dCD);
      source[o] -= correction;
      source[n] += correction;
    }
    if (diffusion) {
      const Eigen::Vector3d& S = mesh.area[f];
      const double k = orthogonal_coefficient(S, mesh.delta[f]);
      const double nonorth = gamma[f] * (S - k * mesh.delta[f]).dot(interpolate(mesh, grad, f));
      source[o] += nonorth;
      source[n] -= nonorth;
    }
  }
}

}  // namespace partita::fluid
