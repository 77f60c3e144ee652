#pragma once
// One run of Qhull's reentrant C API, freed on every path (Qhull keeps its memory in qhT).

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace prehensile::internal {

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
  int run(int dim, std::vector<coordT>& points, const char* flags = "qhull Qt") {
    err_ = open_memstream(&err_text_, &err_size_);
    std::string options_text = flags;
    std::vector<char> options(options_text.begin(), options_text.end());
    options.push_back('\0');
    return qh_new_qhull(&qh_, dim, static_cast<int>(points.size() / static_cast<std::size_t>(dim)),
                        points.data(), False, options.data(), nullptr, err_);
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

}  // namespace prehensile::internal
