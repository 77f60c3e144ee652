#include "property/problem_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace prehensile::property {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr double kPi = std::numbers::pi;

// ---- Random numbers: splitmix64, independent of the standard library's distributions ----

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double logUniform(double lo, double hi) { return lo * std::exp(std::log(hi / lo) * unit()); }
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return unit() < p; }
  /// Index by weights.
  int weighted(std::initializer_list<double> w) {
    double total = 0;
    for (double x : w) total += x;
    double r = unit() * total;
    int i = 0;
    for (double x : w) {
      if (r < x) return i;
      r -= x;
      ++i;
    }
    return i - 1;
  }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[next() % i]);
  }

 private:
  std::uint64_t state_;
};

/// x with `digits` significant digits (readable files; the value is what the file says).
double round(double x, int digits = 4) {
  if (x == 0 || !std::isfinite(x)) return x;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return std::strtod(buffer, nullptr);
}
double roundUp(double x) { return std::ceil(x * 1e4) / 1e4; }
double roundDown(double x) { return std::floor(x * 1e4) / 1e4; }

std::string fmt(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("problem generator: cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---- Hands ----

struct HandInfo {
  const char* key;      ///< Short name for summaries and rescaled file names.
  const char* sidecar;  ///< Repository-relative.
  const char* plugin;   ///< Hand id of a compiled plugin, or "".
  bool planar;
  double unit_in_m;  ///< The sidecar's length unit in metres.
  std::vector<std::string> fingers;
  bool pads;
  std::vector<std::string> dofs;
  std::vector<double> stiffness;      ///< The sidecar's K_q, dof order.
  double tau_min, tau_max;            ///< The sidecar's limits (smallest max where they vary).
  double length;                      ///< A finger's length (the scale of everything else).
  double small_lo, small_hi;          ///< Object half-size: fits between the fingers.
  double large_hi;                    ///< Up to this: large beside the palm.
  double contact_k_lo, contact_k_hi;  ///< Contact stiffness, N/unit.
  double mass_hi;                     ///< Heaviest object, kg.
  double weight;                      ///< How often it is drawn, relative to the others.
  /// When > 0: the hand is drawn with this probability from a stream of its own, before the
  /// others' weighted draw (which then still takes place, and is overridden), so that adding
  /// it left every other problem of a seed as it was.
  double share = 0;
};

/// The contact sites of a hand's sidecar (docs/hand-format.md), the palm's first; none for
/// the others.
std::vector<std::string> siteNames(const std::string& key) {
  if (key == "sah")
    return {"palm",         "thumb_proximal",  "thumb_middle", "index_proximal",
            "index_middle", "middle_proximal", "middle_middle"};
  if (key == "barrett_inner") return {"f1_inner", "f2_inner", "f3_inner"};
  return {};
}

/// How many synergies the hand's sidecar ships.
int synergyCount(const std::string& key) {
  if (key == "sah") return 3;
  if (key == "planar") return 2;
  return 0;
}

const std::vector<HandInfo>& hands() {
  static const std::vector<HandInfo> table = {
      {"planar",
       "hands/planar_two_finger/planar_two_finger.hand.json",
       "planar_two_finger",
       true,
       0.01,
       {"f1", "f2"},
       true,
       {"f1_j1", "f1_j2", "f2_j1", "f2_j2"},
       {1, 1, 1, 1},
       1,
       10,
       1.0,
       0.3,
       1.0,
       2.2,
       0.3,
       5,
       0.05,
       0.3},
      {"mini",
       "tests/data/hands/mini.hand.json",
       "",
       true,
       0.01,
       {"f1"},
       false,
       {"f1_j1", "f1_j2"},
       {1, 2},
       1,
       5,
       1.0,
       0.2,
       0.8,
       1.5,
       0.3,
       5,
       0.03,
       0.07},
      {"sah",
       "hands/schunk_sah/schunk_sah.hand.json",
       "schunk_sah",
       false,
       0.001,
       {"thumb", "index", "middle"},
       true,
       {"thumb_j0", "thumb_j1", "thumb_j2", "thumb_j3", "index_j1", "index_j2", "index_j3",
        "middle_j1", "middle_j2", "middle_j3"},
       {400, 300, 200, 100, 300, 200, 100, 300, 200, 100},
       10,
       1000,
       100,
       12,
       50,
       110,
       0.5,
       20,
       1.5,
       0.3},
      {"barrett",
       "hands/barrett_bh/barrett_bh.hand.json",
       "barrett_bh",
       false,
       0.001,
       {"f1", "f2", "f3"},
       true,
       {"f1_j1", "f1_j2", "f1_j3", "f2_j2", "f2_j3", "f3_j2", "f3_j3"},
       {300, 200, 100, 200, 100, 200, 100},
       10,
       1000,
       100,
       12,
       50,
       100,
       0.5,
       20,
       1.5,
       0.22},
      {"barrett_inner",
       "hands/barrett_bh/barrett_bh_inner.hand.json",
       "",
       false,
       0.001,
       {"f1", "f2", "f3"},
       false,
       {"f1_j1", "f1_j2", "f1_j3", "f2_j2", "f2_j3", "f3_j2", "f3_j3"},
       {150, 150, 150, 150, 150, 150, 150},
       5,
       1000,
       100,
       12,
       50,
       100,
       0.5,
       20,
       1.5,
       0.11},
      // Slow (a start takes about 0.5 s): a small share keeps the average problem cheap.
      {"allegro",
       "hands/allegro_class/allegro_class.hand.json",
       "",
       false,
       1.0,
       {"thumb", "index", "middle", "ring"},
       true,
       {"thumb_j0", "thumb_j1", "thumb_j2", "thumb_j3", "index_j0", "index_j1", "index_j2",
        "index_j3", "middle_j0", "middle_j1", "middle_j2", "middle_j3", "ring_j0", "ring_j1",
        "ring_j2", "ring_j3"},
       {0.4, 0.3, 0.2, 0.1, 0.3, 0.3, 0.2, 0.1, 0.3, 0.3, 0.2, 0.1, 0.3, 0.3, 0.2, 0.1},
       0.01,
       0.7,
       0.12,
       0.02,
       0.05,
       0.1,
       500,
       20000,
       1.0,
       0,
       0.08},
  };
  return table;
}

/// Multiplies the lengths of a URDF (origins, box sizes, cylinder, sphere and capsule
/// dimensions) by `f`; axes, angles and limits stay.
std::string scaleUrdf(const std::string& text, double f) {
  static const std::array<const char*, 5> kTags = {"origin", "box", "cylinder", "sphere",
                                                   "capsule"};
  static const std::array<const char*, 4> kAttributes = {"xyz", "size", "radius", "length"};
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t lt = text.find('<', i);
    if (lt == std::string::npos) {
      out.append(text, i, std::string::npos);
      break;
    }
    out.append(text, i, lt - i);
    const std::size_t gt = text.find('>', lt);
    std::string tag = text.substr(lt, gt == std::string::npos ? std::string::npos : gt - lt + 1);
    i = gt == std::string::npos ? text.size() : gt + 1;
    std::size_t name_end = 1;
    while (name_end < tag.size() && std::isalpha(static_cast<unsigned char>(tag[name_end])))
      ++name_end;
    const std::string name = tag.substr(1, name_end - 1);
    if (std::find_if(kTags.begin(), kTags.end(), [&](const char* t) { return name == t; }) ==
        kTags.end()) {
      out += tag;
      continue;
    }
    for (const char* attribute : kAttributes) {
      const std::string key = std::string(" ") + attribute + "=\"";
      const std::size_t at = tag.find(key);
      if (at == std::string::npos) continue;
      const std::size_t begin = at + key.size();
      const std::size_t end = tag.find('"', begin);
      std::istringstream values(tag.substr(begin, end - begin));
      std::string scaled;
      double v;
      while (values >> v) {
        if (!scaled.empty()) scaled += ' ';
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.12g", v * f);
        scaled += buffer;
      }
      tag.replace(begin, end - begin, scaled);
    }
    out += tag;
  }
  return out;
}

Json scaleNumbers(const Json& j, double f) {
  if (j.is_number()) return round(j.get<double>() * f, 8);
  if (j.is_object() || j.is_array()) {
    Json out = j;
    for (auto& v : out) v = scaleNumbers(v, f);
    return out;
  }
  return j;
}

/// The hand's sidecar rewritten in metres, naming `urdf_name`.
std::string metreSidecar(const std::string& text, const std::string& urdf_name, double f) {
  Json j = Json::parse(text);
  j["name"] = j["name"].get<std::string>() + "_m";
  j["urdf"] = urdf_name;
  j["length_unit"] = "m";
  for (auto& finger : j["fingers"]) {
    Json& c = finger["contact"];
    c["point"] = scaleNumbers(c["point"], f);
    if (c.contains("pad")) {
      c["pad"]["center"] = scaleNumbers(c["pad"]["center"], f);
      c["pad"]["radius"] = scaleNumbers(c["pad"]["radius"], f);
    }
  }
  if (j.contains("contact_sites"))
    for (auto& site : j["contact_sites"]) {
      site["point"] = scaleNumbers(site["point"], f);
      if (site.contains("pad")) {
        site["pad"]["center"] = scaleNumbers(site["pad"]["center"], f);
        site["pad"]["radius"] = scaleNumbers(site["pad"]["radius"], f);
      }
      if (site.contains("slide"))
        for (auto& slide : site["slide"]) slide["range"] = scaleNumbers(slide["range"], f);
    }
  j["joint_stiffness"] = scaleNumbers(j["joint_stiffness"], f);  // N unit / rad
  j["torque_limits"] = scaleNumbers(j["torque_limits"], f);      // N unit
  return j.dump(2) + "\n";
}

// ---- Meshes, written by the generator ----

struct Mesh {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
  int add(double x, double y, double z) {
    v.push_back({x, y, z});
    return static_cast<int>(v.size()) - 1;
  }
  void quad(int a, int b, int c, int d) {
    f.push_back({a, b, c});
    f.push_back({a, c, d});
  }
};

std::string objText(const Mesh& m, double scale) {
  std::ostringstream s;
  s.precision(9);
  s << "# generated by tests/property/problem_generator.cpp\n";
  for (const auto& p : m.v)
    s << "v " << p[0] / scale << " " << p[1] / scale << " " << p[2] / scale << "\n";
  for (const auto& t : m.f) s << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return s.str();
}

std::string stlText(const Mesh& m, double scale) {
  std::ostringstream s;
  s.precision(9);
  s << "solid generated\n";
  for (const auto& t : m.f) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) {
      const auto& p = m.v[k];
      s << "   vertex " << p[0] / scale << " " << p[1] / scale << " " << p[2] / scale << "\n";
    }
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid generated\n";
  return s.str();
}

/// A box of half extents h, each face an n x n grid (welded on load).
Mesh boxMesh(const std::array<double, 3>& h, int n) {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      std::vector<int> ids;
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          std::array<double, 3> p{};
          p[axis] = sign * h[axis];
          p[u] = h[u] * (2.0 * i / n - 1);
          p[w] = h[w] * (2.0 * j / n - 1);
          ids.push_back(m.add(p[0], p[1], p[2]));
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = ids[j * (n + 1) + i], b = ids[j * (n + 1) + i + 1],
                    c = ids[(j + 1) * (n + 1) + i + 1], d = ids[(j + 1) * (n + 1) + i];
          if (sign > 0)
            m.quad(a, b, c, d);
          else
            m.quad(a, d, c, b);
        }
    }
  }
  return m;
}

/// A tube of radius r along an arc of radius R and angle phi in the x-y plane, flat caps;
/// shifted so that the arc's middle is at the origin (the tube's centre line passes there).
Mesh bentTubeMesh(double R, double r, double phi, int n_around, int n_along) {
  Mesh m;
  auto point = [&](double theta, double psi) {
    const double rho = R + r * std::cos(psi);
    return std::array<double, 3>{rho * std::cos(theta) - R, rho * std::sin(theta),
                                 r * std::sin(psi)};
  };
  std::vector<std::vector<int>> ring(n_along + 1);
  for (int i = 0; i <= n_along; ++i) {
    const double theta = -phi / 2 + phi * i / n_along;
    for (int k = 0; k < n_around; ++k) {
      const auto p = point(theta, 2 * kPi * k / n_around);
      ring[i].push_back(m.add(p[0], p[1], p[2]));
    }
  }
  for (int i = 0; i < n_along; ++i)
    for (int k = 0; k < n_around; ++k) {
      const int k1 = (k + 1) % n_around;
      m.quad(ring[i][k], ring[i + 1][k], ring[i + 1][k1], ring[i][k1]);
    }
  for (int end = 0; end <= 1; ++end) {
    const double theta = end ? phi / 2 : -phi / 2;
    const int c = m.add(R * std::cos(theta) - R, R * std::sin(theta), 0);
    const auto& rg = ring[end ? n_along : 0];
    for (int k = 0; k < n_around; ++k) {
      const int k1 = (k + 1) % n_around;
      if (end)
        m.f.push_back({c, rg[k], rg[k1]});
      else
        m.f.push_back({c, rg[k1], rg[k]});
    }
  }
  return m;
}

/// A cup: outer radius Ro, height H (z from 0 to H), wall t, bottom tb, revolved about z.
Mesh cupMesh(double Ro, double H, double t, double tb, int n_around) {
  const double Ri = Ro - t;
  // Profile from the outer bottom centre round to the inner bottom centre.
  std::vector<std::array<double, 2>> profile;  // (radius, z)
  auto line = [&](double r0, double z0, double r1, double z1, int steps) {
    for (int s = 1; s <= steps; ++s)
      profile.push_back({r0 + (r1 - r0) * s / steps, z0 + (z1 - z0) * s / steps});
  };
  const double step = 2 * kPi * Ro / n_around;
  auto steps = [&](double length) {
    return std::max(1, static_cast<int>(std::ceil(length / step)));
  };
  line(0, 0, Ro, 0, steps(Ro));        // outer bottom
  line(Ro, 0, Ro, H, steps(H));        // outer wall
  line(Ro, H, Ri, H, steps(t));        // rim
  line(Ri, H, Ri, tb, steps(H - tb));  // inner wall
  line(Ri, tb, 0, tb, steps(Ri));      // inner bottom (its last point is the centre)
  profile.pop_back();
  Mesh m;
  const int bottom = m.add(0, 0, 0);
  std::vector<std::vector<int>> rings;
  for (const auto& p : profile) {
    std::vector<int> ring;
    for (int k = 0; k < n_around; ++k) {
      const double a = 2 * kPi * k / n_around;
      ring.push_back(m.add(p[0] * std::cos(a), p[0] * std::sin(a), p[1]));
    }
    rings.push_back(ring);
  }
  const int top = m.add(0, 0, tb);
  for (int k = 0; k < n_around; ++k) {
    const int k1 = (k + 1) % n_around;
    m.f.push_back({bottom, rings.front()[k1], rings.front()[k]});
    m.f.push_back({top, rings.back()[k], rings.back()[k1]});
  }
  for (std::size_t i = 0; i + 1 < rings.size(); ++i)
    for (int k = 0; k < n_around; ++k) {
      const int k1 = (k + 1) % n_around;
      m.quad(rings[i][k], rings[i][k1], rings[i + 1][k1], rings[i + 1][k]);
    }
  return m;
}

// ---- The generator ----

struct Region {  // A mesh region (hand unit).
  std::string name;
  std::array<double, 3> center;
  double radius;
};

class Generator {
 public:
  Generator(std::uint64_t seed, std::uint64_t index, const GeneratorOptions& options)
      : rng_(seed * 0x9E3779B97F4A7C15ull ^ (index + 0x632BE59BD9B4E019ull)),
        // The salt is one under which none of the problems docs/fuzzing.md, the corpus and
        // the tests name by seed and index (s100-i3904, ...) draws a hand by share.
        own_(seed * 0xD1B54A32D192ED03ull ^ (index + 0x8CB92BA72F3D8DDBull)),
        extra_(seed * 0x9FB21C651E98DF25ull ^ (index + 0xC13FA9A902A6328Full)),
        options_(options) {
    rng_.next();
    own_.next();
    extra_.next();
    out_.name = "s" + std::to_string(seed) + "-i" + std::to_string(index);
  }

  GeneratedProblem run() {
    const auto& table = hands();
    // Hands with a share of their own first (each from its own stream), then the weighted
    // draw among the others, made in any case so that the main stream stays as it was.
    const HandInfo* own = nullptr;
    for (const auto& h : table)
      if (h.share > 0 && own_.chance(h.share) && !own) own = &h;
    std::vector<double> w;
    for (const auto& h : table) w.push_back(h.share > 0 ? 0.0 : h.weight);
    int pick = 0;
    {
      double total = 0, r;
      for (double x : w) total += x;
      r = rng_.unit() * total;
      for (pick = 0; pick + 1 < static_cast<int>(w.size()) && r >= w[pick]; ++pick) r -= w[pick];
    }
    hand_ = own ? own : &table[pick];
    // Rescaled to metres: only hands not in metres already.
    metres_ = rng_.chance(0.15) && hand_->unit_in_m != 1.0;
    f_ = metres_ ? hand_->unit_in_m : 1.0;
    const std::string unit =
        metres_ || hand_->unit_in_m == 1.0 ? "m" : (hand_->unit_in_m == 0.01 ? "cm" : "mm");

    Json p;
    p["format"] = "prehensile-problem/1";
    p["name"] = out_.name;
    p["hand"] = handReference();
    p["object"] = object();
    summary_ =
        std::string(hand_->key) + " " + unit + " | " + object_summary_ + (large_ ? " (large)" : "");
    contacts(p);
    sitesAndSynergies(p);
    jointStiffness(p);
    torqueLimits(p);
    wrench(p);
    if (rng_.chance(0.2)) palmBounds(p);
    if (rng_.chance(0.05)) p["phalanx_samples"] = rng_.integer(1, 8);
    solver(p);
    p["description"] = summary_;
    // "description" first after the name, for the reader.
    Json ordered;
    for (const char* k : {"format", "name", "description"}) ordered[k] = p[k];
    for (auto it = p.begin(); it != p.end(); ++it)
      if (!ordered.contains(it.key())) ordered[it.key()] = it.value();
    out_.json = ordered.dump(2) + "\n";
    out_.summary = summary_;
    return out_;
  }

 private:
  double L(double x) const { return round(x * f_); }  // a length in the problem's unit
  double T(double x) const { return round(x * f_); }  // a torque or N unit / rad
  double K(double x) const { return round(x / f_); }  // N / unit

  Json handReference() {
    if (metres_) {
      const fs::path sidecar = options_.repo_root / hand_->sidecar;
      const std::string sidecar_text = readText(sidecar);
      const std::string urdf_name = Json::parse(sidecar_text)["urdf"].get<std::string>();
      const std::string stem = std::string(hand_->key) + "_m";
      out_.files.push_back(
          {stem + ".urdf", scaleUrdf(readText(sidecar.parent_path() / urdf_name), f_)});
      out_.files.push_back({stem + ".hand.json", metreSidecar(sidecar_text, stem + ".urdf", f_)});
      return stem + ".hand.json";
    }
    if (*hand_->plugin && rng_.chance(0.3)) return hand_->plugin;
    return hand_->sidecar;
  }

  /// Half-size of the object: mostly between the fingers, sometimes large beside the palm.
  double size() {
    large_ = rng_.chance(0.3);
    return large_ ? rng_.uniform(hand_->small_hi, hand_->large_hi)
                  : rng_.uniform(hand_->small_lo, hand_->small_hi);
  }

  Json object() {
    const double s = size();
    Json o;
    if (hand_->planar) {
      const double a = L(s * rng_.uniform(0.6, 1.0)), b = L(s * rng_.uniform(0.3, 1.0));
      o = {{"type", "ellipse"}, {"semi_axes", {a, b}}};
      type_ = "ellipse";
      object_summary_ = "ellipse " + fmt(a) + " x " + fmt(b);
      domains_ = {{{0, 2 * kPi}}};
      object_size_ = std::max(a, b);
      return o;
    }
    switch (rng_.weighted({0.2, 0.14, 0.2, 0.16, 0.3})) {
      case 0: {
        const double a = L(s * rng_.uniform(0.4, 1)), b = L(s * rng_.uniform(0.4, 1)),
                     c = L(s * rng_.uniform(0.4, 1));
        o = {{"type", "ellipsoid"}, {"semi_axes", {a, b, c}}};
        type_ = "ellipsoid";
        object_summary_ = "ellipsoid " + fmt(a) + " " + fmt(b) + " " + fmt(c);
        domains_ = {{{0, 2 * kPi}, {0, kPi}}};
        object_size_ = std::max({a, b, c});
        break;
      }
      case 1: {
        const double r = L(s * rng_.uniform(0.5, 1));
        o = {{"type", "sphere"}, {"radius", r}};
        type_ = "sphere";
        object_summary_ = "sphere " + fmt(r);
        domains_ = {{{0, 2 * kPi}, {0, kPi}}};
        object_size_ = r;
        break;
      }
      case 2: {
        const double r = L(s * rng_.uniform(0.25, 0.8)), length = L(s * rng_.uniform(0.6, 4));
        o = {{"type", "cylinder"}, {"radius", r}, {"length", length}};
        type_ = "cylinder";
        object_summary_ = "cylinder r " + fmt(r) + " length " + fmt(length);
        domains_ = {
            {{0, 2 * kPi}, {-length / 2, length / 2}}, {{-1, 1}, {-1, 1}}, {{-1, 1}, {-1, 1}}};
        patch_names_ = {"side", "top", "bottom"};
        object_size_ = std::max(r, length / 2);
        break;
      }
      case 3: {
        const double a = L(s * rng_.uniform(0.4, 1)), b = L(s * rng_.uniform(0.4, 1)),
                     c = L(s * rng_.uniform(0.4, 1));
        const bool extreme = rng_.chance(0.15);
        const double e1 = round(extreme ? rng_.uniform(0.1, 1.9) : rng_.uniform(0.3, 1.5), 3);
        const double e2 = round(extreme ? rng_.uniform(0.1, 1.9) : rng_.uniform(0.3, 1.5), 3);
        o = {{"type", "superquadric"}, {"semi_axes", {a, b, c}}, {"exponents", {e1, e2}}};
        type_ = "superquadric";
        object_summary_ = "superquadric " + fmt(a) + " " + fmt(b) + " " + fmt(c) + " e " + fmt(e1) +
                          " " + fmt(e2);
        domains_ = {{{0, 2 * kPi}, {0, kPi}}};
        object_size_ = std::max({a, b, c});
        break;
      }
      default:
        o = mesh(s);
        break;
    }
    return o;
  }

  Json mesh(double s) {
    type_ = "mesh";
    Mesh m;
    std::vector<Region> regions;
    const int shape = rng_.weighted({0.4, 0.3, 0.3});
    auto region = [&](const std::string& name, std::array<double, 3> c, double r) {
      regions.push_back({name, {L(c[0]), L(c[1]), L(c[2])}, round(r * f_, 3)});
    };
    if (shape == 0) {  // box
      std::array<double, 3> h = {s * rng_.uniform(0.3, 1), s * rng_.uniform(0.3, 1),
                                 s * rng_.uniform(0.3, 1)};
      for (double& x : h) x = round(x, 3);
      m = boxMesh(h, rng_.integer(1, 3));
      object_summary_ = "mesh box " + fmt(2 * h[0] * f_) + " x " + fmt(2 * h[1] * f_) + " x " +
                        fmt(2 * h[2] * f_);
      const int n = rng_.weighted({0.15, 0.6, 0.25}) + 1;
      int pair_axis = 0, pair_sign = 1;
      for (int k = 0; k < n; ++k) {
        // Regions 0 and 1 on opposite faces (a pinch across the box), the third anywhere.
        if (k != 1) {
          pair_axis = rng_.integer(0, 2);
          pair_sign = rng_.chance(0.5) ? 1 : -1;
        }
        const int axis = pair_axis, sign = k == 1 ? -pair_sign : pair_sign;
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        // The chart's square [-r, r]^2 turns freely in the face: r sqrt 2 must fit.
        const double r = std::min(h[u], h[w]) * rng_.uniform(0.2, 0.5);
        std::array<double, 3> c{};
        c[axis] = sign * h[axis];
        c[u] = rng_.uniform(-1, 1) * std::max(0.0, 0.95 * h[u] - r * std::sqrt(2.0));
        c[w] = rng_.uniform(-1, 1) * std::max(0.0, 0.95 * h[w] - r * std::sqrt(2.0));
        region("face" + std::to_string(k), c, r);
      }
    } else if (shape == 1) {  // bent tube
      const double r = round(s * rng_.uniform(0.25, 0.6), 3);
      const double R = round(r * rng_.uniform(1.8, 5), 3);
      const double phi = round(rng_.uniform(kPi / 3, 1.2 * kPi), 3);
      const int along = std::clamp(static_cast<int>(R * phi / (2 * kPi * r / 48)), 16, 96);
      m = bentTubeMesh(R, r, phi, 48, along);
      object_summary_ =
          "mesh bent tube r " + fmt(r * f_) + " R " + fmt(R * f_) + " angle " + fmt(phi);
      const int n = rng_.weighted({0.15, 0.6, 0.25}) + 1;
      double pair_theta = 0, pair_psi = 0;
      for (int k = 0; k < n; ++k) {
        // On the tube, away from its ends: outside, on top, below or inside the bend.
        // Regions 0 and 1 face each other across the tube (a pinch), the third anywhere.
        if (k != 1) {
          pair_theta = rng_.uniform(-1, 1);
          pair_psi = std::array<double, 4>{0, kPi / 2, -kPi / 2, kPi}[rng_.integer(0, 3)];
        }
        const double psi = k == 1 ? pair_psi + kPi : pair_psi;
        const double rho = R + r * std::cos(psi);
        // Inside the bend the surface is a saddle whose tighter radius is R - r (and flat
        // charts fit less of it): smaller regions there.
        const double inside = std::cos(psi) < -0.5 ? std::min(1.0, 0.6 * (R - r) / r) : 1.0;
        const double radius = r * rng_.uniform(0.2, 0.35) * inside;
        // The chart's square (corners at radius sqrt 2) and its fit (1.8 radii) stay clear of
        // the flat ends: at most this far from the middle of the arc.
        const double theta = pair_theta * std::max(0.0, phi / 2 - 2.0 * radius / rho);
        region("tube" + std::to_string(k),
               {rho * std::cos(theta) - R, rho * std::sin(theta), r * std::sin(psi)}, radius);
      }
    } else {  // concave cup
      const double Ro = round(s * rng_.uniform(0.4, 0.9), 3);
      const double H = round(s * rng_.uniform(0.8, 2.0), 3);
      const double t = round(Ro * rng_.uniform(0.08, 0.25), 3);
      const double tb = round(std::min(t * rng_.uniform(0.8, 1.5), H / 3), 3);
      m = cupMesh(Ro, H, t, tb, 64);
      object_summary_ =
          "mesh cup r " + fmt(Ro * f_) + " height " + fmt(H * f_) + " wall " + fmt(t * f_);
      const int n = rng_.weighted({0.15, 0.6, 0.25}) + 1;
      double pair_angle = 0;
      for (int k = 0; k < n; ++k) {
        // Regions 0 and 1 on opposite sides of the outer wall (a pinch), the third anywhere.
        if (k != 1) pair_angle = rng_.uniform(0, 2 * kPi);
        const int where = k == 1 ? 0 : rng_.weighted({0.7, 0.15, 0.15});
        const double a = k == 1 ? pair_angle + kPi : pair_angle;
        if (where == 0 || where == 2) {  // outer wall, or inner (concave) wall
          const double radius = where == 0 ? Ro : Ro - t;
          const double r = std::min(0.25 * (H - tb), 0.3 * radius) * rng_.uniform(0.5, 1);
          const double z = rng_.uniform(std::max(tb, 0.0) + r * 1.5, H - r * 1.5);
          region(std::string(where == 0 ? "outer" : "inner") + std::to_string(k),
                 {radius * std::cos(a), radius * std::sin(a), z}, r);
        } else {  // underneath
          const double r = 0.45 * Ro * rng_.uniform(0.4, 1) / std::sqrt(2.0);
          region("bottom" + std::to_string(k), {0, 0, 0}, r);
        }
      }
    }
    // The file in the hand's unit, in another unit named by "unit", or scaled by "scale".
    Json o = {{"type", "mesh"}};
    const bool stl = rng_.chance(0.3);
    const std::string file = stl ? "object.stl" : "object.obj";
    o["file"] = file;
    double file_unit_in_hand = 1.0;  // one file unit in hand units (as written in the problem)
    const double hand_unit_m = metres_ ? 1.0 : hand_->unit_in_m;
    switch (rng_.weighted({0.4, 0.4, 0.2})) {
      case 1: {
        const std::pair<const char*, double> units[] = {
            {"m", 1}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}};
        const auto& u = units[rng_.integer(0, 3)];
        o["unit"] = u.first;
        file_unit_in_hand = u.second / hand_unit_m;
        break;
      }
      case 2:
        file_unit_in_hand = round(rng_.logUniform(0.1, 10), 3);
        o["scale"] = file_unit_in_hand;
        break;
      default:
        break;
    }
    // Vertices in hand units are f_ times the generator's; the file divides by its unit.
    for (auto& p : m.v)
      for (double& x : p) x *= f_;
    out_.files.push_back(
        {file, stl ? stlText(m, file_unit_in_hand) : objText(m, file_unit_in_hand)});
    Json rs = Json::array();
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const Region& r = regions[i];
      Json j = Json::object();
      // Unnamed regions are region<i>.
      const bool named = rng_.chance(0.8);
      if (named) j["name"] = r.name;
      j["center"] = {r.center[0], r.center[1], r.center[2]};
      j["radius"] = r.radius;
      rs.push_back(j);
      patch_names_.push_back(named ? r.name : "region" + std::to_string(i));
      domains_.push_back({{-r.radius, r.radius}, {-r.radius, r.radius}});
    }
    o["regions"] = rs;
    double extent = 0;
    for (const auto& p : m.v)
      for (double x : p) extent = std::max(extent, std::abs(x));
    object_size_ = extent;
    return o;
  }

  /// A region of patch `patch`: the whole patch (nothing written), or part of it.
  void region(Json& c, int patch) {
    const bool named = !patch_names_.empty() && rng_.chance(0.6);
    const auto& d = domains_[patch];
    const bool sub = rng_.chance(type_ == "mesh" ? 0.15 : 0.25);
    if (patch == 0 && !sub && rng_.chance(0.7)) return;
    Json r;
    if (named)
      r["patch"] = patch_names_[patch];
    else
      r["patch"] = patch;
    if (sub) {
      Json lower = Json::array(), upper = Json::array();
      for (const auto& [lo, hi] : d) {
        const double width = (hi - lo) * rng_.uniform(0.15, 0.8);
        const double a = lo + (hi - lo - width) * rng_.unit();
        double l = std::clamp(roundUp(a), lo, hi), u = std::clamp(roundDown(a + width), lo, hi);
        if (l > u) std::swap(l, u);
        lower.push_back(l);
        upper.push_back(u);
      }
      if (hand_->planar) {
        r["lower"] = lower[0];
        r["upper"] = upper[0];
      } else {
        r["lower"] = lower;
        r["upper"] = upper;
      }
    }
    c["region"] = r;
  }

  /// A contact model's settings (defaults or one contact's overrides).
  Json contactSettings(bool full) {
    Json c;
    const int model = rng_.weighted({0.12, 0.6, 0.28});
    const char* names[] = {"PC", "PCWF", "SF"};
    const double kn = rng_.logUniform(hand_->contact_k_lo, hand_->contact_k_hi);
    const double kt = kn * rng_.uniform(0.3, 1.5);
    const double ktors = kn * std::pow(hand_->length / 20, 2) * rng_.uniform(0.1, 2);
    Json k = Json::array();
    k.push_back(K(kn));
    if (model >= 1) {
      k.push_back(K(kt));
      if (!hand_->planar) k.push_back(K(kt));
    }
    if (model == 2) k.push_back(T(ktors));  // N unit / rad
    if (full || rng_.chance(0.5)) c["model"] = names[model];
    if (full || rng_.chance(0.5)) c["friction"] = round(rng_.logUniform(0.1, 1.2), 3);
    if (model == 2 && (full || rng_.chance(0.5)))
      c["torsional_friction"] = L(hand_->length * rng_.uniform(0.005, 0.1));
    // A number sets every spring; the model's own count otherwise.
    if (full || c.contains("model")) c["stiffness"] = rng_.chance(0.3) ? Json(K(kn)) : k;
    if (full || rng_.chance(0.5)) c["align_normal"] = rng_.chance(0.4);
    if (hand_->pads && (full || rng_.chance(0.5)))
      c["fingertip"] = rng_.chance(0.65) ? "pad" : "point";
    return c;
  }

  void contacts(Json& p) {
    std::vector<int> fingers(hand_->fingers.size());
    for (std::size_t i = 0; i < fingers.size(); ++i) fingers[i] = static_cast<int>(i);
    int count = static_cast<int>(fingers.size());
    // Mostly every finger; sometimes fewer (two of three more often than one).
    if (count > 1 && rng_.chance(0.2)) count = rng_.chance(0.7) ? count - 1 : 1;
    if (rng_.chance(0.3) || count < static_cast<int>(fingers.size())) rng_.shuffle(fingers);
    fingers.resize(count);
    const bool defaults = rng_.chance(0.85);
    if (defaults) p["contact_defaults"] = contactSettings(true);
    // Contacts written out, or left to the default (every finger, patch 0) when that is what
    // was drawn and the defaults say the rest.
    const bool implicit = defaults && count == static_cast<int>(hand_->fingers.size()) &&
                          patch_names_.empty() && rng_.chance(0.2);
    std::string s;
    if (!implicit) {
      Json cs = Json::array();
      for (int finger : fingers) {
        Json c = {{"finger", hand_->fingers[finger]}};
        const int patches = static_cast<int>(domains_.size());
        // Meshes: mostly the first contact on region 0 and the others on region 1 (the
        // pinch the regions were made for), else any region.
        int patch = patches > 1 ? rng_.integer(0, patches - 1) : 0;
        if (type_ == "mesh" && patches > 1 && rng_.chance(0.75)) patch = cs.empty() ? 0 : 1;
        region(c, patch);
        if (!defaults || rng_.chance(0.3)) {
          Json o = contactSettings(!defaults);
          for (auto it = o.begin(); it != o.end(); ++it) c[it.key()] = it.value();
          // An overridden model needs springs of its own count.
          if (c.contains("model") && !c.contains("stiffness")) c["stiffness"] = K(1.0);
        }
        cs.push_back(c);
        s += (s.empty() ? "" : ",") + hand_->fingers[finger];
      }
      p["contacts"] = cs;
    } else {
      s = "all fingers";
    }
    summary_ += " | " + s;
    if (defaults) {
      const Json& d = p["contact_defaults"];
      summary_ += " " + d["model"].get<std::string>() + " mu " + fmt(d["friction"].get<double>()) +
                  (d["align_normal"].get<bool>() ? " aligned" : "") +
                  (d.contains("fingertip") ? " " + d["fingertip"].get<std::string>() : "");
    }
  }

  /// Contacts at the hand's sites (phalanges, palm) and a reference hand on synergies, each
  /// now and then, from a stream of their own so that every other draw stays as it was.
  void sitesAndSynergies(Json& p) {
    std::vector<std::string> sites = siteNames(hand_->key);
    if (!sites.empty() && p.contains("contacts") && extra_.chance(0.25)) {
      extra_.shuffle(sites);
      sites.resize(static_cast<std::size_t>(extra_.integer(1, std::min<int>(3, sites.size()))));
      std::string s;
      for (const std::string& site : sites) {
        Json c = {{"site", site}};
        // A palm site carries no torsion spring: PC or PCWF of its own there.
        if (site == "palm" || extra_.chance(0.3)) {
          const bool pc = extra_.chance(0.2);
          const double kn = extra_.logUniform(hand_->contact_k_lo, hand_->contact_k_hi);
          c["model"] = pc ? "PC" : "PCWF";
          c["stiffness"] = pc ? Json::array({K(kn)}) : Json::array({K(kn), K(kn), K(kn)});
          c["friction"] = round(extra_.logUniform(0.2, 1.2), 3);
        }
        p["contacts"].push_back(c);
        s += (s.empty() ? "" : ",") + site;
      }
      summary_ += " | sites " + s;
    }
    const int k = synergyCount(hand_->key);
    if (k > 0 && extra_.chance(0.12)) {
      const int count = extra_.integer(1, k);
      p["synergies"] = {{"count", count}};
      summary_ += " | " + std::to_string(count) + " synergies";
    }
  }

  Json dofValues(const std::vector<double>& values, double unit) {
    const int form = rng_.weighted({0.3, 0.35, 0.35});
    if (form == 0) return T(values[0] * unit);
    if (form == 1) {
      Json a = Json::array();
      for (double v : values) a.push_back(T(v * unit));
      return a;
    }
    Json o = Json::object();
    for (std::size_t i = 0; i < values.size(); ++i)
      if (rng_.chance(0.6)) o[hand_->dofs[i]] = T(values[i] * unit);
    if (o.empty()) o[hand_->dofs[0]] = T(values[0] * unit);
    return o;
  }

  void jointStiffness(Json& p) {
    if (rng_.chance(0.4)) return;
    std::vector<double> k = hand_->stiffness;
    const double common = rng_.logUniform(0.3, 3);
    for (double& x : k) x *= common * rng_.logUniform(0.7, 1.4);
    p["joint_stiffness"] = dofValues(k, 1.0);
  }

  void torqueLimits(Json& p) {
    if (rng_.chance(0.3)) return;
    Json t = Json::object();
    const std::size_t n = hand_->dofs.size();
    // Below the hand's smallest max and above its min, so that either bound alone is valid.
    if (rng_.chance(0.8)) {
      std::vector<double> lo(n);
      // Up to 0.8 of what the hand's own limits ask (the planar hand meets at most about 0.8
      // of its tau_min = 1: kinestatic-model.md).
      const double base = rng_.chance(0.2) ? 0.0 : rng_.uniform(0.02, 0.8) * hand_->tau_min;
      for (double& x : lo) x = base * rng_.uniform(0.8, 1.2);
      t["min"] = dofValues(lo, 1.0);
    }
    if (rng_.chance(0.6)) {
      std::vector<double> hi(n);
      const double base = rng_.logUniform(3 * hand_->tau_min, 2 * hand_->tau_max);
      for (double& x : hi) x = base * rng_.uniform(0.8, 1.2);
      t["max"] = dofValues(hi, 1.0);
    }
    if (!t.empty()) p["torque_limits"] = t;
  }

  void wrench(Json& p) {
    const int kind = rng_.weighted({0.45, 0.4, 0.15});
    if (kind == 0) return;
    std::array<double, 3> F{}, M{}, r{};
    const double size = object_size_;
    for (double& x : r) x = rng_.uniform(-0.4, 0.4) * size;
    if (hand_->planar) r[2] = 0;
    if (kind == 1) {  // gravity of a mass at an offset from the object origin
      const double mass = rng_.logUniform(0.01, hand_->mass_hi);
      std::array<double, 3> d{rng_.uniform(-1, 1), rng_.uniform(-1, 1),
                              hand_->planar ? 0.0 : rng_.uniform(-1, 1)};
      const double n = std::hypot(d[0], d[1], d[2]);
      if (n < 1e-3) d = {0, -1, 0};
      for (int i = 0; i < 3; ++i) F[i] = 9.81 * mass * d[i] / std::max(n, 1e-3);
      summary_ += " | gravity " + fmt(mass) + " kg";
    } else {
      for (double& x : F) x = rng_.uniform(-1, 1) * 9.81 * hand_->mass_hi * 0.5;
      if (hand_->planar) F[2] = 0;
      summary_ += " | wrench";
    }
    // M = r x F (N unit)
    M = {r[1] * F[2] - r[2] * F[1], r[2] * F[0] - r[0] * F[2], r[0] * F[1] - r[1] * F[0]};
    if (hand_->planar) M[0] = M[1] = 0;
    Json w = Json::array();
    for (double x : F) w.push_back(round(x));
    for (double x : M) w.push_back(round(x));  // r already in the problem's unit
    p["external_wrench"] = w;
  }

  void palmBounds(Json& p) {
    Json lo = Json::array(), hi = Json::array();
    for (int i = 0; i < 3; ++i) {
      const double b = (object_size_ + 2 * hand_->length * f_) * rng_.uniform(1, 2);
      lo.push_back(-round(b, 3));
      hi.push_back(round(b, 3));
    }
    p["palm_bounds"] = {{"lower", lo}, {"upper", hi}};
    summary_ += " | palm bounds";
  }

  void solver(Json& p) {
    Json s;
    s["starts"] = options_.starts;
    s["seed"] = rng_.integer(0, 999999);
    s["threads"] = 1;
    if (rng_.chance(0.05)) {
      s["method"] = "auglag";
      summary_ += " | auglag";
    }
    if (rng_.chance(0.05)) {
      s["staged_initialisation"] = false;
      summary_ += " | unstaged";
    }
    if (rng_.chance(0.3)) s["staged_attempts"] = rng_.integer(1, 4);
    if (rng_.chance(0.1)) s["max_iterations"] = rng_.integer(30, 400);
    // No wall-clock budget: a start cut short by a loaded machine would change the result.
    s["max_seconds_per_start"] = 1000;
    if (rng_.chance(0.1)) s["feasibility_tolerance"] = round(rng_.logUniform(1e-8, 1e-6), 2);
    if (rng_.chance(0.1)) s["max_solutions"] = rng_.integer(1, 5);
    p["solver"] = s;
  }

  Rng rng_;
  Rng own_;    ///< The stream of the hands drawn by share (HandInfo::share).
  Rng extra_;  ///< The stream of site contacts and synergies (sitesAndSynergies).
  GeneratorOptions options_;
  GeneratedProblem out_;
  const HandInfo* hand_ = nullptr;
  bool metres_ = false;
  double f_ = 1.0;
  bool large_ = false;
  std::string type_, object_summary_, summary_;
  std::vector<std::vector<std::pair<double, double>>> domains_;  // per patch, per parameter
  std::vector<std::string> patch_names_;
  double object_size_ = 1.0;
};

}  // namespace

GeneratedProblem generateProblem(std::uint64_t seed, std::uint64_t index,
                                 const GeneratorOptions& options) {
  return Generator(seed, index, options).run();
}

fs::path writeProblem(const GeneratedProblem& problem, const fs::path& folder) {
  fs::create_directories(folder);
  auto write = [&](const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path.string());
  };
  for (const GeneratedFile& f : problem.files) write(folder / f.name, f.text);
  write(folder / "problem.json", problem.json);
  return folder / "problem.json";
}

}  // namespace prehensile::property
