// The frames of a TUM sequence a tool uses (--first, --every, --max-frames), and the median of a
// per-frame figure: shared by the tools that go through a sequence frame by frame.
#pragma once

#include <algorithm>
#include <vector>

#include "polyhedral_exploration/core/tum_dataset.h"

namespace polyhedral_exploration {

// Frames first, first + every, ... of `sequence`, at most max_frames of them (0: all).
inline std::vector<const TumFrame*> selectFrames(const TumSequence& sequence, int first, int every,
                                                 int max_frames) {
  std::vector<const TumFrame*> frames;
  for (size_t i = first; i < sequence.frames.size(); i += every) {
    if (max_frames > 0 && static_cast<int>(frames.size()) >= max_frames) break;
    frames.push_back(&sequence.frames[i]);
  }
  return frames;
}

// The upper median (0 for none).
inline double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace polyhedral_exploration
