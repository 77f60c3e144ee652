#include "kinematics/convex_hull.hpp"

#include <Eigen/Geometry>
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
  // "Qt" triangulates Qhull's merged facets; the triangles of one facet share its
  // hyperplane. The planes are the merged facets', the edges those between two of them (not
  // the diagonals a triangulation adds inside a face).
  std::vector<std::pair<std::pair<int, int>, int>> edge_planes;  // (edge, plane index)
  facetT* facet;
  FORALLfacets {
    // Qhull's hyperplane: normal . x + offset = 0, outward normal.
    const Eigen::Vector4d plane(facet->normal[0], facet->normal[1], facet->normal[2],
                                -facet->offset);
    int plane_index = -1;
    for (std::size_t k = 0; k < hull.planes.size() && plane_index < 0; ++k)
      if (hull.planes[k] == plane) plane_index = static_cast<int>(k);
    if (plane_index < 0) {
      plane_index = static_cast<int>(hull.planes.size());
      hull.planes.push_back(plane);
    }
    std::vector<int> ids;
    vertexT** vertexp;
    FOREACHvertex_(facet->vertices) ids.push_back(index[qh_pointid(qh, vertex->point)]);
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = i + 1; j < ids.size(); ++j)
        edge_planes.push_back({{std::min(ids[i], ids[j]), std::max(ids[i], ids[j])}, plane_index});
    if (ids.size() == 3) {
      Eigen::Vector3i t(ids[0], ids[1], ids[2]);
      const auto& v = hull.vertices;
      if ((v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).dot(plane.head<3>()) < 0.0)
        std::swap(t[1], t[2]);
      hull.triangles.push_back(t);
    }
  }
  std::sort(edge_planes.begin(), edge_planes.end());
  for (std::size_t i = 0; i < edge_planes.size();) {
    std::size_t j = i;
    bool crease = false;
    while (j < edge_planes.size() && edge_planes[j].first == edge_planes[i].first) {
      crease = crease || edge_planes[j].second != edge_planes[i].second;
      ++j;
    }
    if (crease) hull.edges.push_back(edge_planes[i].first);
    i = j;
  }
  return hull;
}

}  // namespace prehensile::internal
