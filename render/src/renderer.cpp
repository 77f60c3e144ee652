#include "prehensile/render/renderer.hpp"

#include <stdexcept>
#include <string>

namespace prehensile::render {

Image Renderer::render(const Scene& scene, int width, int height) {
  for (const auto& [name, value] : {std::pair{"width", width}, std::pair{"height", height}}) {
    if (value < kMinImageSize || value > kMaxImageSize) {
      throw std::invalid_argument(std::string("image ") + name + " " + std::to_string(value) +
                                  " is outside [" + std::to_string(kMinImageSize) + ", " +
                                  std::to_string(kMaxImageSize) + "] pixels");
    }
  }
  Image image = doRender(scene, width, height);
  drawLegend(scene, image);
  return image;
}

}  // namespace prehensile::render
