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

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace prehensile {
namespace {

// Owns one Qhull run; frees it on every path (Qhull keeps its memory in qhT).
class QhullRun {
 public:
  QhullRun() { qh_zero(&qh_, nullptr); }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
    if (err_) std::fclose(err_);
    std::free(err_text_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  // Returns Qhull's exit code; on failure error() holds its message.
  int run(int dim, std::vector<coordT>& points) {
    err_ = open_memstream(&err_text_, &err_size_);
    char options[] = "qhull Qt";
    return qh_new_qhull(&qh_, dim, static_cast<int>(points.size() / static_cast<std::size_t>(dim)),
                        points.data(), False, options, nullptr, err_);
  }
  std::string error() {
    if (err_) std::fflush(err_);
    return err_text_ ? std::string(err_text_, err_size_) : std::string();
  }
  qhT* get() { return &qh_; }

 private:
  qhT qh_;
  FILE* err_ = nullptr;
  char* err_text_ = nullptr;
  std::size_t err_size_ = 0;
};

}  // namespace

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
