// Private to core: LSD radix sort of (64-bit key, 32-bit value) pairs by key,
// stable (equal keys keep their order), skipping digits all keys share.
// 5-10x faster than std::sort on the millions of edge keys of large meshes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace ropecage::core::detail {

struct KeyValue {
  std::uint64_t key;
  std::int32_t value;
};

inline void radixSort(std::vector<KeyValue>& a) {
  constexpr int kBits = 11, kBuckets = 1 << kBits, kPasses = (64 + kBits - 1) / kBits;
  const std::size_t n = a.size();
  if (n < 256) {
    // Insertion sort keeps small inputs cheap and stable.
    for (std::size_t i = 1; i < n; ++i) {
      const KeyValue x = a[i];
      std::size_t j = i;
      while (j > 0 && a[j - 1].key > x.key) {
        a[j] = a[j - 1];
        --j;
      }
      a[j] = x;
    }
    return;
  }
  std::vector<std::array<std::uint32_t, kBuckets>> count(kPasses);
  for (auto& c : count) c.fill(0);
  for (const KeyValue& x : a)
    for (int p = 0; p < kPasses; ++p) ++count[p][(x.key >> (p * kBits)) & (kBuckets - 1)];
  std::vector<KeyValue> tmp(n);
  std::vector<KeyValue>* src = &a;
  std::vector<KeyValue>* dst = &tmp;
  for (int p = 0; p < kPasses; ++p) {
    auto& c = count[p];
    bool trivial = false;
    for (std::uint32_t x : c)
      if (x == n) trivial = true;
    if (trivial) continue;  // every key has the same digit here
    std::uint32_t sum = 0;
    for (auto& x : c) {
      const std::uint32_t t = x;
      x = sum;
      sum += t;
    }
    const int shift = p * kBits;
    for (const KeyValue& x : *src) (*dst)[c[(x.key >> shift) & (kBuckets - 1)]++] = x;
    std::swap(src, dst);
  }
  if (src != &a) a.swap(*src);
}

}  // namespace ropecage::core::detail

namespace ropecage::core::detail {

/// Halfedges (3·f + k, from t[k] to t[k+1]) of the used faces of a soup
/// grouped by undirected edge, in the order a sort on the key (min, max) of
/// their endpoints gives (and halfedge id within a group) — by two counting
/// passes over the vertices instead of a sort. Halfedges with equal
/// endpoints are left out. Group g is order[start[g] .. start[g+1]).
template <class Tris, class Use>
void undirectedEdgeGroups(const Tris& tris, int nv, const Use& use, std::vector<int>& order,
                          std::vector<int>& start) {
  const int nf = static_cast<int>(tris.size());
  // by_min[v]: halfedges whose smaller endpoint is v.
  std::vector<int> first(static_cast<std::size_t>(nv) + 1, 0);
  for (int f = 0; f < nf; ++f) {
    if (!use(f)) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = tris[f][k], b = tris[f][(k + 1) % 3];
      if (a != b) ++first[std::min(a, b) + 1];
    }
  }
  for (int v = 0; v < nv; ++v) first[v + 1] += first[v];
  std::vector<std::pair<int, int>> items(first[nv]);  // (other endpoint, halfedge)
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (int f = 0; f < nf; ++f) {
      if (!use(f)) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = tris[f][k], b = tris[f][(k + 1) % 3];
        if (a == b) continue;
        const int lo = std::min(a, b), hi = std::max(a, b);
        items[fill[lo]++] = {hi, 3 * f + k};
      }
    }
  }
  order.clear();
  start.clear();
  order.reserve(items.size());
  start.reserve(items.size() / 2 + 1);
  for (int v = 0; v < nv; ++v) {
    auto* b = items.data() + first[v];
    auto* e = items.data() + first[v + 1];
    // Small lists: insertion sort by (other, halfedge).
    for (auto* p = b + 1; p < e; ++p) {
      const auto x = *p;
      auto* q = p;
      while (q > b && *(q - 1) > x) {
        *q = *(q - 1);
        --q;
      }
      *q = x;
    }
    for (auto* p = b; p < e; ++p) {
      if (p == b || p->first != (p - 1)->first) start.push_back(static_cast<int>(order.size()));
      order.push_back(p->second);
    }
  }
  start.push_back(static_cast<int>(order.size()));
}

}  // namespace ropecage::core::detail
