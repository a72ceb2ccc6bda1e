// The reducer's order of removals: contribution values, bands and the exact heap, tile sweeps,
// stopping (see grid_reducer.h).
#include "polyhedral_exploration/core/grid_reducer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace polyhedral_exploration {
namespace grid_reduction {

ReductionReport Reducer::run() {
  fileAll();
  while (!stopped()) {
    if (!buckets_[0].empty()) {
      removeBand(0);
    } else if (exact_) {
      removeLowestFromHeap();
    } else {
      removeNextBand();
    }
  }
  for (int v = 0; v < mesh_.vertexSlots(); ++v) settle(v);  // values left stale by a stop
  report_.vertices_after = mesh_.vertexCount();
  report_.faces_after = mesh_.faceCount();
  report_.type_changed_samples = type_changed_;
  report_.type_change_cost = type_change_cost_;
  report_.type_agreement =
      1.0 - static_cast<double>(type_changed_) / std::max(1, mesh_.originalFaceCount());
  report_.stop_value = lowestRemainingValue();
  if (report_.stop_reason == "exhausted" && report_.budget_refused > 0) {
    report_.stop_reason = "type_budget";
  }
  return report_;
}

void Reducer::file(int v, double contribution_value) {
  state_[v].value = static_cast<float>(contribution_value);
  int band = bandOf(contribution_value);
  if (band == kHeapBand) {
    heap_.set(v, state_[v].value);
    state_[v].band = kHeapBand;
    return;
  }
  if (state_[v].band == kHeapBand) heap_.erase(v);
  band = std::max(band, std::min(current_band_, kMaxBands - 1));  // overdue: this band
  if (state_[v].band != band) {
    state_[v].band = band;
    if (band == processing_band_ && tileOf(v) == current_tile_) {
      tile_next_.push_back(v);  // the tile being swept takes it in its next pass
    } else {
      buckets_[band].push_back(v);
    }
  }
}

void Reducer::fileAll() {
  std::vector<std::pair<int, float>> heap_items;
  for (int v = 0; v < mesh_.vertexSlots(); ++v) {
    if (!mesh_.vertexAlive(v)) continue;
    mesh_.ring(v, &ring_);
    const VertexClass cls = classify(v, ring_);
    if (cls.role == VertexRole::kLocked) continue;
    const double x = value(v, ring_, cls);
    state_[v].value = static_cast<float>(x);
    if (bandOf(x) == kHeapBand) {  // built at once in O(n) below
      state_[v].band = kHeapBand;
      heap_items.emplace_back(v, state_[v].value);
    } else {
      file(v, x);
    }
  }
  if (exact_) heap_.assign(heap_items);
}

void Reducer::removeLowestFromHeap() {
  if (heap_.empty()) {
    report_.stop_reason = "exhausted";
    return;
  }
  if (heap_.topKey() > config_.limit) {
    report_.stop_reason = "limit";
    return;
  }
  const int v = heap_.top();
  heap_.pop();
  state_[v].band = kNotFiled;
  if (removeVertex(v)) {
    for (int w : removed_ring_.vertices) reevaluate(w);
  }
}

void Reducer::removeNextBand() {
  while (current_band_ < kMaxBands && buckets_[current_band_].empty()) ++current_band_;
  if (current_band_ >= kMaxBands) {
    report_.stop_reason = "exhausted";
    return;
  }
  if (bandLowerBound(current_band_) > config_.limit) {
    report_.stop_reason = "limit";
    return;
  }
  removeBand(current_band_);
}

void Reducer::removeBand(int band) {
  band_list_.swap(buckets_[band]);
  buckets_[band].clear();
  keys_.clear();
  for (int v : band_list_) keys_.push_back((static_cast<uint64_t>(tileOf(v)) << 32) | v);
  std::sort(keys_.begin(), keys_.end());
  keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
  processing_band_ = band;
  for (size_t begin = 0; begin < keys_.size() && !stopped();) {
    size_t end = begin;
    while (end < keys_.size() && (keys_[end] >> 32) == (keys_[begin] >> 32)) ++end;
    current_tile_ = static_cast<int>(keys_[begin] >> 32);
    pass_list_.clear();
    for (size_t i = begin; i < end; ++i)
      pass_list_.push_back(static_cast<int>(keys_[i] & 0xffffffffu));
    while (!pass_list_.empty() && !stopped()) removeTilePass(band);
    begin = end;
  }
  current_tile_ = -1;
  processing_band_ = -1;
}

void Reducer::removeTilePass(int band) {
  ++report_.passes;
  ++pass_;
  std::sort(pass_list_.begin(), pass_list_.end());
  pass_list_.erase(std::unique(pass_list_.begin(), pass_list_.end()), pass_list_.end());
  const int lag = 2 * mesh_.width() + 2;
  size_t settled = 0;  // touched_list_[0, settled) is re-evaluated
  const size_t n = pass_list_.size();
  for (size_t i = 0; i < n; ++i) {
    if (i + 16 < n) {
      mesh_.prefetchVertex(pass_list_[i + 16]);
      __builtin_prefetch(&state_[pass_list_[i + 16]]);
    }
    if (i + 8 < n) mesh_.prefetchVertexFace(pass_list_[i + 8]);
    if (i + 4 < n) mesh_.prefetchFaceNeighbours(pass_list_[i + 4]);
    const int v = pass_list_[i];
    while (settled < touched_list_.size() && touched_list_[settled] < v - lag) {
      settle(touched_list_[settled++]);
    }
    if (state_[v].band != band || !mesh_.vertexAlive(v)) continue;  // re-filed elsewhere, or gone
    if (state_[v].touched_pass == pass_ || targetReached()) {
      tile_next_.push_back(v);
      continue;
    }
    if (state_[v].dirty) {  // touched in an earlier pass of this tile: evaluate now, once
      state_[v].dirty = 0;
      reevaluate(v);
      if (state_[v].band != band) continue;  // moved to another band
    }
    if (state_[v].value > config_.limit) {  // only in the band holding the limit
      state_[v].band = kOverLimit;
      continue;
    }
    state_[v].band = kNotFiled;
    if (removeVertex(v)) {
      for (int w : removed_ring_.vertices) touch(w);
    }
  }
  while (settled < touched_list_.size()) settle(touched_list_[settled++]);
  touched_list_.clear();
  pass_list_.swap(tile_next_);
  tile_next_.clear();
}

}  // namespace grid_reduction
}  // namespace polyhedral_exploration
