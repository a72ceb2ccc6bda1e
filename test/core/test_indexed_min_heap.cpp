// The indexed binary heap (thesis 5.3) under random operations, against a reference.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <utility>

#include "polyhedral_exploration/core/indexed_min_heap.h"

namespace pe = polyhedral_exploration;

TEST(IndexedMinHeap, InvariantsHoldUnderRandomUpdates) {
  for (unsigned seed : {1u, 2u, 3u, 42u}) {
    std::mt19937 rng(seed);
    const int capacity = 500;
    pe::IndexedMinHeap heap(capacity);
    std::map<int, float> reference;  // id -> key
    std::uniform_int_distribution<int> id_of(0, capacity - 1), op_of(0, 9);
    std::uniform_real_distribution<float> key_of(0.0f, 1.0f);
    for (int step = 0; step < 20000; ++step) {
      const int op = op_of(rng), id = id_of(rng);
      if (op < 5) {  // insert or change key (up or down)
        const float key = key_of(rng);
        heap.set(id, key);
        reference[id] = key;
      } else if (op < 7) {
        heap.erase(id);
        reference.erase(id);
      } else if (!reference.empty()) {  // pop the minimum
        std::set<std::pair<float, int>> order;
        for (const auto& e : reference) order.emplace(e.second, e.first);
        ASSERT_EQ(heap.top(), order.begin()->second) << "seed " << seed << " step " << step;
        ASSERT_EQ(heap.topKey(), order.begin()->first);
        heap.pop();
        reference.erase(order.begin()->second);
      }
      ASSERT_EQ(heap.size(), static_cast<int>(reference.size()));
      ASSERT_EQ(heap.contains(id), reference.count(id) == 1);
      if (step % 97 == 0) {
        ASSERT_TRUE(heap.checkInvariants()) << "seed " << seed << " step " << step;
      }
    }
    ASSERT_TRUE(heap.checkInvariants());
  }
}

TEST(IndexedMinHeap, AssignBuildsAValidHeapAndPopsInOrder) {
  std::vector<std::pair<int, float>> items;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> key_of(0.0f, 10.0f);
  for (int id = 0; id < 1000; ++id) items.emplace_back(id, key_of(rng));
  pe::IndexedMinHeap heap(1000);
  heap.assign(items);
  ASSERT_TRUE(heap.checkInvariants());
  float last = -1.0f;
  int last_id = -1;
  while (!heap.empty()) {
    const float key = heap.topKey();
    const int id = heap.top();
    ASSERT_TRUE(key > last || (key == last && id > last_id));  // ties leave in id order
    last = key;
    last_id = id;
    heap.pop();
  }
}

TEST(IndexedMinHeap, EqualKeysLeaveInIdOrder) {
  pe::IndexedMinHeap heap(10);
  for (int id : {7, 3, 9, 1, 5}) heap.set(id, 0.0f);
  std::vector<int> order;
  while (!heap.empty()) {
    order.push_back(heap.top());
    heap.pop();
  }
  EXPECT_EQ(order, (std::vector<int>{1, 3, 5, 7, 9}));
}
