#include "kinematics/convex_hull.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <map>
#include <stdexcept>

#include "internal/qhull_run.hpp"

namespace prehensile::internal {

ConvexHull convexHull(const std::vector<Eigen::Vector3d>& points) {
  ConvexHull hull;
  if (points.size() < 4) return hull;
  // A flat or degenerate set has no interior: Qhull would fail on it.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(cov).singularValues();
  if (!(sv(0) > 0) || sv(2) <= 1e-12 * sv(0)) return hull;

  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const Eigen::Vector3d& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  QhullRun run;
  if (run.run(3, coords, "qhull Qt") != 0)
    throw std::runtime_error("convex hull: Qhull failed: " + run.error());
  qhT* qh = run.get();
  std::map<int, int> index;  // Qhull point id -> hull vertex
  vertexT* vertex;
  FORALLvertices {
    const int id = qh_pointid(qh, vertex->point);
    index[id] = static_cast<int>(hull.vertices.size());
    hull.vertices.emplace_back(vertex->point[0], vertex->point[1], vertex->point[2]);
  }
  std::vector<std::pair<int, int>> edges;
  facetT* facet;
  FORALLfacets {
    // Qhull's hyperplane: normal . x + offset = 0, outward normal.
    hull.planes.emplace_back(facet->normal[0], facet->normal[1], facet->normal[2], -facet->offset);
    std::vector<int> ids;
    vertexT** vertexp;
    FOREACHvertex_(facet->vertices) ids.push_back(index[qh_pointid(qh, vertex->point)]);
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = i + 1; j < ids.size(); ++j)
        edges.emplace_back(std::min(ids[i], ids[j]), std::max(ids[i], ids[j]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  hull.edges = std::move(edges);
  return hull;
}

}  // namespace prehensile::internal
