// Private to topology: an indexed 4-ary min-heap with decrease-key for the
// Dijkstra searches (no stale entries; ties broken by index, so the order
// of settling is deterministic).
#pragma once

#include <algorithm>
#include <vector>

namespace ropecage::topology {
namespace {

/// Indexed 4-ary min-heap with decrease-key (no stale entries); keys are the
/// caller's distances, copied into the heap's entries when pushed (so that
/// comparing the four children reads one cache line, not four random ones).
class IndexedHeap {
 public:
  IndexedHeap(int n, const std::vector<double>& key) : pos_(n, -1), key_(key) { heap_.reserve(1024); }
  bool empty() const { return heap_.empty(); }
  /// Inserts v or moves it up after its key decreased.
  void push(int v) {
    int i = pos_[v];
    if (i < 0) {
      i = static_cast<int>(heap_.size());
      heap_.push_back({key_[v], v});
    }
    up(i, {key_[v], v});
  }
  int pop() {
    const int top = heap_.front().v;
    pos_[top] = -2;  // settled
    const Entry last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) down(0, last);
    return top;
  }
  bool settled(int v) const { return pos_[v] == -2; }

 private:
  struct Entry {
    double k;
    int v;
  };
  static bool less(const Entry& a, const Entry& b) { return a.k < b.k || (a.k == b.k && a.v < b.v); }
  void up(int i, Entry e) {
    while (i > 0) {
      const int p = (i - 1) / 4;
      if (!less(e, heap_[p])) break;
      heap_[i] = heap_[p];
      pos_[heap_[i].v] = i;
      i = p;
    }
    heap_[i] = e;
    pos_[e.v] = i;
  }
  void down(int i, Entry e) {
    const int n = static_cast<int>(heap_.size());
    for (;;) {
      const int c0 = 4 * i + 1;
      if (c0 >= n) break;
      int best = c0;
      const int c1 = std::min(c0 + 4, n);
      for (int c = c0 + 1; c < c1; ++c)
        if (less(heap_[c], heap_[best])) best = c;
      if (!less(heap_[best], e)) break;
      heap_[i] = heap_[best];
      pos_[heap_[i].v] = i;
      i = best;
    }
    heap_[i] = e;
    pos_[e.v] = i;
  }
  std::vector<Entry> heap_;
  std::vector<int> pos_;  // index in heap_, −1 never pushed, −2 settled
  const std::vector<double>& key_;
};


}  // namespace
}  // namespace ropecage::topology
