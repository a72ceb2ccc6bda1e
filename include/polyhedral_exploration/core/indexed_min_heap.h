// An indexed binary min-heap with key updates (thesis 5.3, 5.5.1): ids are dense integers, each
// id's heap position is tracked so that a key can be changed or an id erased in O(log n). Equal
// keys leave in id order, which makes the order deterministic.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace polyhedral_exploration {

class IndexedMinHeap {
 public:
  // Ids are in [0, capacity).
  explicit IndexedMinHeap(int capacity = 0) : position_(capacity, -1) {}

  bool empty() const { return entries_.empty(); }
  int size() const { return static_cast<int>(entries_.size()); }
  bool contains(int id) const { return position_[id] >= 0; }
  int top() const { return entries_.front().id; }
  float topKey() const { return entries_.front().key; }
  float key(int id) const { return entries_[position_[id]].key; }

  // Replaces the content by the given (id, key) pairs in O(n) (Floyd's heap construction).
  void assign(const std::vector<std::pair<int, float>>& items) {
    for (const Entry& e : entries_) position_[e.id] = -1;
    entries_.clear();
    entries_.reserve(items.size());
    for (const auto& item : items) {
      position_[item.first] = static_cast<int>(entries_.size());
      entries_.push_back(Entry{item.second, item.first});
    }
    for (int i = size() / 2 - 1; i >= 0; --i) siftDown(i);
  }

  // Inserts id, or changes its key when it is already in the heap.
  void set(int id, float key) {
    const int at = position_[id];
    if (at < 0) {
      position_[id] = size();
      entries_.push_back(Entry{key, id});
      siftUp(size() - 1);
      return;
    }
    entries_[at].key = key;
    siftUp(at);
    siftDown(position_[id]);
  }

  void pop() { erase(top()); }

  void erase(int id) {
    const int at = position_[id];
    if (at < 0) return;
    position_[id] = -1;
    const int last = size() - 1;
    if (at != last) {
      entries_[at] = entries_[last];
      position_[entries_[at].id] = at;
      entries_.pop_back();
      siftDown(at);
      siftUp(at);
    } else {
      entries_.pop_back();
    }
  }

  // For tests: the heap order and the position index agree everywhere.
  bool checkInvariants() const {
    for (int i = 0; i < size(); ++i) {
      if (position_[entries_[i].id] != i) return false;
      if (i > 0 && before(entries_[i], entries_[(i - 1) / 2])) return false;
    }
    int indexed = 0;
    for (int p : position_) indexed += p >= 0 ? 1 : 0;
    return indexed == size();
  }

 private:
  struct Entry {
    float key;
    int32_t id;
  };

  static bool before(const Entry& a, const Entry& b) {
    return a.key < b.key || (a.key == b.key && a.id < b.id);
  }

  void siftUp(int i) {
    const Entry moving = entries_[i];
    while (i > 0) {
      const int parent = (i - 1) / 2;
      if (!before(moving, entries_[parent])) break;
      entries_[i] = entries_[parent];
      position_[entries_[i].id] = i;
      i = parent;
    }
    entries_[i] = moving;
    position_[moving.id] = i;
  }

  void siftDown(int i) {
    const Entry moving = entries_[i];
    const int n = size();
    while (true) {
      int child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && before(entries_[child + 1], entries_[child])) ++child;
      if (!before(entries_[child], moving)) break;
      entries_[i] = entries_[child];
      position_[entries_[i].id] = i;
      i = child;
    }
    entries_[i] = moving;
    position_[moving.id] = i;
  }

  std::vector<Entry> entries_;
  std::vector<int32_t> position_;  // heap index of each id, -1 when absent
};

}  // namespace polyhedral_exploration
