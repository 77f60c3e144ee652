// The grasp wrench space hull through Qhull's reentrant C API.
#include <Eigen/SVD>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "prehensile/core/analysis/grasp_quality.hpp"

#include "internal/qhull_run.hpp"

namespace prehensile {
using internal::QhullRun;

WrenchSpace wrenchSpace(const Eigen::MatrixXd& points) {
  WrenchSpace ws;
  const int dim = static_cast<int>(points.rows());
  const Eigen::Index n = points.cols();
  if (dim < 2 || n < dim + 1) return ws;
  // A set spanning less than the wrench space has an empty interior: no hull volume, and the
  // origin cannot be interior (Qhull would fail on the flat simplex instead).
  const Eigen::MatrixXd centred = points.colwise() - points.rowwise().mean();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  if (!(sv(0) > 0) || sv(dim - 1) <= 1e-9 * sv(0)) return ws;

  std::vector<coordT> coords(static_cast<std::size_t>(dim * n));
  for (Eigen::Index j = 0; j < n; ++j)
    for (int i = 0; i < dim; ++i) coords[static_cast<std::size_t>(j * dim + i)] = points(i, j);
  QhullRun run;
  if (run.run(dim, coords) != 0)
    throw std::runtime_error("grasp wrench space: Qhull failed: " + run.error());
  qhT* qh = run.get();
  qh_getarea(qh, qh->facet_list);
  ws.volume = qh->totvol;
  // Facet hyperplanes: normal . x + offset = 0, outward normals, so an interior origin has
  // offset < 0 on every facet and its distance to the facet is -offset.
  double eps = std::numeric_limits<double>::infinity();
  facetT* facet;
  FORALLfacets { eps = std::min(eps, -facet->offset); }
  // Distances within round-off of zero mean the origin is on the boundary.
  const double tol = 1e-12 * sv(0);
  ws.epsilon = eps > tol ? eps : 0.0;
  ws.force_closure = ws.epsilon > 0.0;
  return ws;
}

}  // namespace prehensile
