// Closed-loop images resized the way the training images were. Ingest shrinks camera images to the
// model's input with OpenCV's area averaging (ftncfm_influence image_decode.cpp) and stores uint8;
// PolicyModel resizes other sizes with antialiased bilinear interpolation in float, which is not
// the same image. This decorator area-resizes every observation image to width x height (uint8)
// before the wrapped policy sees it, so a policy acts on the pixels it was trained on.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ftncfm_core/policy.h"

namespace ftncfm {
namespace sim {

class IngestResizePolicy : public Policy {
 public:
  IngestResizePolicy(std::unique_ptr<Policy> inner, int width, int height);
  void reset(const std::string& instruction) override { inner_->reset(instruction); }
  std::vector<float> act(const Observation& obs) override;
  std::string name() const override { return inner_->name(); }

 private:
  std::unique_ptr<Policy> inner_;
  int width_, height_;
};

}  // namespace sim
}  // namespace ftncfm
