#pragma once
// An OSMesa GL 3.3 core context rendering into memory (no display needed).

#include <cstdint>
#include <memory>
#include <vector>

#include "app/render/headless_context.hpp"
#include "core/common/result.hpp"

namespace haptoscope::app {

class OsMesaContext : public HeadlessContext {
 public:
  [[nodiscard]] static Result<std::unique_ptr<OsMesaContext>> create(int width, int height);
  ~OsMesaContext() override;
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  OsMesaContext() = default;
  void* context_ = nullptr;  // OSMesaContext
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
};

}  // namespace haptoscope::app
