// prehensile-cli hand show: the hand alone, with its link frames, fingertip contacts, normals,
// pads and contact sites, so that a sidecar is checked by eye.

#include "hand_show.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "data_paths.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"
#include "prehensile/render/image.hpp"
#include "prehensile/render/primitives.hpp"
#include "prehensile/render/renderer.hpp"
#include "prehensile/render/scene_builder.hpp"

namespace prehensile::cli {

namespace {

namespace pr = prehensile::render;

/// The dof values of a named posture, or of "J=V,..." settings on the zero posture.
Eigen::VectorXd posture(const HandModel& hand, const std::string& text) {
  const Eigen::VectorXd zero =
      Eigen::VectorXd::Zero(hand.dofCount()).cwiseMax(hand.dof_lower).cwiseMin(hand.dof_upper);
  if (text == "zero") return zero;
  if (text == "open") return hand.dof_lower;
  if (text == "closed") return hand.dof_upper;
  if (text == "mid") return 0.5 * (hand.dof_lower + hand.dof_upper);
  Eigen::VectorXd q = zero;
  std::stringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    const auto eq = item.find('=');
    double v = 0;
    if (eq == std::string::npos || !parseNumber(item.substr(eq + 1), v))
      throw std::invalid_argument(
          "--posture expects zero, open, mid, closed or JOINT=RAD,..., got '" + text + "'");
    const std::string name = item.substr(0, eq);
    int k = -1;
    for (int i = 0; i < hand.dofCount(); ++i)
      if (hand.dof_names[static_cast<std::size_t>(i)] == name) k = i;
    if (k < 0) throw std::invalid_argument("--posture: the hand has no joint '" + name + "'");
    q(k) = v;
  }
  return q;
}

}  // namespace

int runHandShow(const std::vector<std::string>& args) {
  std::string id, out, posture_text = "zero", view = "iso";
  PackagePaths packages;
  std::vector<std::filesystem::path> plugin_dirs;
  int width = 1280, height = 960;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--out" || arg == "--posture" || arg == "--view" || arg == "--package-path" ||
        arg == "--plugin-path" || arg == "--size") {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "prehensile-cli hand show: %s needs a value\n", arg.c_str());
        return 2;
      }
      const std::string v = args[++i];
      if (arg == "--out") out = v;
      if (arg == "--posture") posture_text = v;
      if (arg == "--view") view = v;
      if (arg == "--plugin-path") plugin_dirs.emplace_back(v);
      if (arg == "--package-path") {
        std::string error;
        if (!addPackagePath(v, packages, error)) {
          std::fprintf(stderr, "prehensile-cli hand show: %s\n", error.c_str());
          return 2;
        }
      }
      if (arg == "--size") {
        const auto x = v.find('x');
        if (x == std::string::npos || !parseNumber(v.substr(0, x), width) ||
            !parseNumber(v.substr(x + 1), height)) {
          std::fprintf(stderr, "prehensile-cli hand show: --size expects WxH, got '%s'\n",
                       v.c_str());
          return 2;
        }
      }
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "prehensile-cli hand show: unknown option '%s'\n", arg.c_str());
      return 2;
    } else {
      id = arg;
    }
  }
  if (id.empty() || out.empty()) {
    std::fputs(
        "usage: prehensile-cli hand show ID|SIDECAR --out PNG [--posture "
        "zero|open|mid|closed|J=V,...] [--view iso|front|side|top] [--size WxH] "
        "[--plugin-path DIR]...\n",
        stderr);
    return 2;
  }
  try {
    std::shared_ptr<const HandModel> hand;
    std::error_code ec;
    if (std::filesystem::is_regular_file(id, ec)) {
      hand = std::make_shared<const HandModel>(loadHand(id, packages));
    } else if (const plugin::HandRegistry hands = scanHands(plugin_dirs);
               const plugin::HandEntry* e = hands.find(id)) {
      hand = e->hand;
    } else {
      throw std::invalid_argument("'" + id + "' is neither a sidecar file nor a hand id (see " +
                                  "prehensile-cli hands)");
    }
    const Eigen::VectorXd q = posture(*hand, posture_text);
    HandState state(*hand);
    forwardKinematics(*hand, q, state);
    const double L = 1000.0 * clearanceTolerance(*hand);  // the hand's reach
    pr::Scene scene;
    const int skipped = pr::addHand(scene, *hand, Eigen::Isometry3d::Identity(), q,
                                    {0.62f, 0.64f, 0.68f, 0.55f}, "hand");
    // Link frames: x red, y green, z blue; the tip frames longer.
    const pr::Color axis_colors[3] = {
        {0.85f, 0.1f, 0.1f, 1.0f}, {0.1f, 0.6f, 0.1f, 1.0f}, {0.1f, 0.2f, 0.9f, 1.0f}};
    for (int a = 0; a < 3; ++a) {
      pr::LineSet axes;
      axes.color = axis_colors[a];
      axes.width_px = 2.0f;
      for (std::size_t l = 0; l < hand->links.size(); ++l) {
        bool tip = false;
        for (const Finger& f : hand->fingers) tip = tip || f.tip_link == static_cast<int>(l);
        const double len = (tip ? 0.12 : 0.06) * L;
        axes.points.push_back(state.X_PL[l].translation());
        axes.points.push_back(state.X_PL[l] * (len * Eigen::Vector3d::Unit(a)));
      }
      scene.lines.push_back(std::move(axes));
    }
    const pr::Color contact{0.55f, 0.15f, 0.65f, 1.0f}, pad{0.2f, 0.55f, 0.95f, 0.35f};
    const int sphere = scene.addMesh(pr::makeSphere(1.0, 32));
    for (const Finger& f : hand->fingers) {
      const Eigen::Isometry3d& X = state.X_PL[static_cast<std::size_t>(f.tip_link)];
      const Eigen::Vector3d p = X * f.contact.p_T;
      scene.points.push_back({p, 0.012 * L, contact});
      scene.arrows.push_back({p, p + 0.12 * L * (X.linear() * f.contact.n_T), 0.003 * L, contact});
      if (f.contact.pad.enabled) {
        pr::MeshInstance i;
        i.mesh = sphere;
        i.X_WM =
            Eigen::Translation3d(X * f.contact.pad.center_T) * Eigen::Scaling(f.contact.pad.radius);
        i.color = pad;
        i.group = "pad";
        scene.instances.push_back(i);
      }
    }
    // Contact sites (phalanges, palm): the point, its normal and the stretch it slides over.
    const pr::Color site{0.95f, 0.5f, 0.1f, 1.0f};
    pr::LineSet slides;
    slides.color = site;
    slides.width_px = 4.0f;
    for (const ContactSite& cs : hand->sites) {
      const Eigen::Isometry3d& X = state.X_PL[static_cast<std::size_t>(cs.link)];
      const Eigen::Vector3d p = X * cs.contact.p_T;
      scene.points.push_back({p, 0.01 * L, site});
      scene.arrows.push_back({p, p + 0.08 * L * (X.linear() * cs.contact.n_T), 0.003 * L, site});
      const ContactSlide& slide = cs.contact.slide;
      for (int d = 0; d < slide.count; ++d) {
        const Eigen::Vector3d dir = X.linear() * slide.direction[static_cast<std::size_t>(d)];
        slides.points.push_back(p + slide.lower[static_cast<std::size_t>(d)] * dir);
        slides.points.push_back(p + slide.upper[static_cast<std::size_t>(d)] * dir);
      }
    }
    if (!slides.points.empty()) scene.lines.push_back(std::move(slides));
    scene.legend = {
        {"links (" + std::to_string(hand->links.size()) + ")", {0.62f, 0.64f, 0.68f, 1}},
        {"frames x / y / z (tips longer)", axis_colors[0]},
        {"contact point, normal", contact},
        {"pad", {pad.r, pad.g, pad.b, 1}}};
    if (!hand->sites.empty())
      scene.legend.push_back(
          {"contact sites (" + std::to_string(hand->sites.size()) + "), slide", site});
    scene.camera.preset = pr::parseViewPreset(view);
    auto renderer = pr::makeOsMesaRenderer();
    pr::writePng(renderer->render(scene, width, height), out);
    const std::string unread =
        skipped ? ", " + std::to_string(skipped) + " mesh shapes unreadable" : std::string();
    std::printf("%s: %s at posture %s, %d fingers, %d dofs%s -> %s\n", hand->name.c_str(),
                id.c_str(), posture_text.c_str(), hand->fingerCount(), hand->dofCount(),
                unread.c_str(), out.c_str());
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "prehensile-cli hand show: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli hand show: %s\n", e.what());
    return 2;
  }
}

}  // namespace prehensile::cli
