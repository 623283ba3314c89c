#include "simplify.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "dp_enclosure.h"
#include "dp_neighbours.h"
#include "dp_overlap.h"
#include "prefetch.h"
#include "redundancy.h"

namespace dp {

namespace {

// A binary max-heap of DP indices keyed by R, with the position of every index so a key can
// change in place. Equal keys pop the smaller order[i] first, so the order is deterministic.
// Each slot holds its key, so sifting reads the heap array alone.
class IndexedMaxHeap {
 public:
  IndexedMaxHeap(const std::vector<double>& keys, const std::vector<uint32_t>& order)
      : heap_(keys.size()), pos_(keys.size()) {
    for (uint32_t i = 0; i < heap_.size(); ++i) place(i, {keys[i], i, order[i]});
    for (size_t k = heap_.size() / 2; k-- > 0;) down(k);
  }
  bool empty() const { return heap_.empty(); }
  bool contains(uint32_t i) const { return pos_[i] >= 0; }
  uint32_t pop() {
    const uint32_t top = heap_[0].id;
    heap_[0] = heap_.back();
    heap_.pop_back();
    pos_[top] = -1;
    if (!heap_.empty()) down(0);
    return top;
  }
  void update(uint32_t i, double key) {
    Slot& slot = heap_[size_t(pos_[i])];
    const double old = slot.key;
    slot.key = key;
    if (key > old) up(size_t(pos_[i]));
    else down(size_t(pos_[i]));
  }

 private:
  struct Slot {
    double key;
    uint32_t id;
    uint32_t order;
  };
  static bool before(const Slot& x, const Slot& y) {
    return x.key > y.key || (x.key == y.key && x.order < y.order);
  }
  void place(size_t k, const Slot& slot) {
    heap_[k] = slot;
    pos_[slot.id] = int32_t(k);
  }
  void up(size_t k) {
    const Slot slot = heap_[k];
    while (k > 0 && before(slot, heap_[(k - 1) / 2])) {
      place(k, heap_[(k - 1) / 2]);
      k = (k - 1) / 2;
    }
    place(k, slot);
  }
  void down(size_t k) {
    const Slot slot = heap_[k];
    for (;;) {
      size_t child = 2 * k + 1;
      if (child >= heap_.size()) break;
      if (child + 1 < heap_.size() && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], slot)) break;
      place(k, heap_[child]);
      k = child;
    }
    place(k, slot);
  }

  std::vector<Slot> heap_;
  std::vector<int32_t> pos_;  // −1 once popped
};

// N(p): each member with its redundancy_term(p, q) next to it (one array: the sets are
// scanned far more often than they change, and the scans are memory-bound), and the terms'
// running sum, so R(p) after a change costs O(1). `apart` is PairStamps' list, next to the
// set it is scanned with (an array of its own cost meshes 1.6%).
struct NeighbourSet {
  struct Entry {
    uint32_t id;
    float term;  // single precision is plenty for ordering a heap, and halves the scans
  };
  std::vector<Entry> entries;
  std::vector<uint32_t> apart;
  double sum = 0.0;
  double redundancy() const { return dp::redundancy(sum, entries.size()); }
  void add(uint32_t q, float term) {
    entries.push_back({q, term});
    sum += term;
  }
  size_t find(uint32_t q) const {
    size_t k = 0;
    while (entries[k].id != q) ++k;
    return k;
  }
  void remove_at(size_t k) {
    sum -= entries[k].term;
    entries[k] = entries.back();
    entries.pop_back();
  }
};

// The pairs eq. 5 has already looked at: q2 ∈ N(q1), or found not to overlap q1 (overlap is
// fixed, and the same pair is offered again and again). Both kinds answer row(q1).known(q2)
// for a DP q1 still in the heap and any q2 not deleted, between begin(N(q1), p) and the next
// begin, which returns p's slot in N(q1). A row is a value: the stores into the sets between
// its lookups cannot alias it.
//
// PairMatrix: one bit a pair, n²/8 bytes, so for small components (a patch): an O(1) lookup.
class PairMatrix {
 public:
  PairMatrix(size_t n, std::vector<NeighbourSet>&) : stride_((n + 63) / 64), bits_(stride_ * n, 0) {}
  void prefetch(uint32_t) const {}
  size_t begin(const NeighbourSet& s1, uint32_t p) { return s1.find(p); }
  struct Row {
    const uint64_t* bits;
    bool known(uint32_t q2) const { return bits[q2 / 64] >> (q2 % 64) & 1; }
  };
  Row row(uint32_t q1) const { return {&bits_[q1 * stride_]}; }
  // q1 and q2 met: as neighbours, or apart (both the same here).
  void met(uint32_t q1, uint32_t q2, bool /*apart*/, bool /*q2_live*/) {
    bits_[q1 * stride_ + q2 / 64] |= uint64_t(1) << (q2 % 64);
    bits_[q2 * stride_ + q1 / 64] |= uint64_t(1) << (q1 % 64);
  }

 private:
  size_t stride_;
  std::vector<uint64_t> bits_;
};

// PairStamps, for any size: each DP's list of DPs found apart, in its NeighbourSet;
// begin(N(q1), p) stamps N(q1) and that list, O(|N(q1)| + |apart(q1)|). Only lists of DPs
// still in the heap are kept (a popped DP's set is emptied).
class PairStamps {
 public:
  PairStamps(size_t n, std::vector<NeighbourSet>& sets) : mark_(n, 0), sets_(sets) {}
  void prefetch(uint32_t q) const { dp::prefetch(sets_[q].apart.data()); }
  size_t begin(const NeighbourSet& s1, uint32_t p) {
    // Locals: the stores into mark could alias members of the same type.
    uint32_t* const mark = mark_.data();
    const uint32_t stamp = ++stamp_;
    size_t at_p = 0;  // found in the same pass
    for (size_t k = 0; k < s1.entries.size(); ++k) {
      const uint32_t id = s1.entries[k].id;
      mark[id] = stamp;
      if (id == p) at_p = k;
    }
    for (uint32_t r : s1.apart) mark[r] = stamp;
    return at_p;
  }
  struct Row {
    const uint32_t* mark;
    uint32_t stamp;
    bool known(uint32_t q2) const { return mark[q2] == stamp; }
  };
  Row row(uint32_t) const { return {mark_.data(), stamp_}; }
  void met(uint32_t q1, uint32_t q2, bool apart, bool q2_live) {
    if (!apart) return;  // N(q1) itself records it
    sets_[q1].apart.push_back(q2);
    if (q2_live) sets_[q2].apart.push_back(q1);
  }

 private:
  std::vector<uint32_t> mark_;
  uint32_t stamp_ = 0;
  std::vector<NeighbourSet>& sets_;
};

// Counts pops over all components and reports every kEvery of them.
struct PopCounter {
  static constexpr size_t kEvery = 4096;
  const SimplifyProgress& report;
  size_t done, total;
  void pop() {
    if (++done % kEvery == 0 && report) report(done, total);
  }
};

// The greedy loop over one connected component of the neighbour graph; equal keys pop the
// smaller order[p] first. Known is PairMatrix or PairStamps.
template <class Known>
class GreedyLoop {
 public:
  GreedyLoop(const std::vector<TangentRect>& rects, std::vector<std::vector<uint32_t>> neighbours,
             const std::vector<uint32_t>& order);
  bool done() const { return heap_.empty(); }
  void pop();
  std::vector<uint32_t> kept;  // in pop order

 private:
  static IndexedMaxHeap initial_sets(const std::vector<TangentRect>& rects,
                                     std::vector<std::vector<uint32_t>>& neighbours,
                                     const std::vector<uint32_t>& order,
                                     std::vector<NeighbourSet>& sets, Known& known);
  void delete_dp(uint32_t p);

  const std::vector<TangentRect>& rects_;
  std::vector<NeighbourSet> sets_;
  Known known_;
  IndexedMaxHeap heap_;
  std::vector<uint32_t> np_;     // N(p) of the DP just popped
  std::vector<uint32_t> split_;  // N(p) again, the DPs still in the heap first
};

template <class Known>
GreedyLoop<Known>::GreedyLoop(const std::vector<TangentRect>& rects,
                              std::vector<std::vector<uint32_t>> neighbours,
                              const std::vector<uint32_t>& order)
    : rects_(rects),
      sets_(rects.size()),
      known_(rects.size(), sets_),
      heap_(initial_sets(rects, neighbours, order, sets_, known_)) {}

template <class Known>
IndexedMaxHeap GreedyLoop<Known>::initial_sets(const std::vector<TangentRect>& rects,
                                               std::vector<std::vector<uint32_t>>& neighbours,
                                               const std::vector<uint32_t>& order,
                                               std::vector<NeighbourSet>& sets, Known& known) {
  std::vector<double> keys(rects.size());
  for (uint32_t p = 0; p < rects.size(); ++p) {
    sets[p].entries.reserve(neighbours[p].size());
    for (uint32_t q : neighbours[p]) {
      // The term is symmetric (a sum of the same two values), so N(q) has it when q < p.
      const auto& back = sets[q].entries;
      const auto it = q < p ? std::find_if(back.begin(), back.end(), [p](const auto& e) { return e.id == p; })
                            : back.end();
      sets[p].add(q, it != back.end() ? it->term : float(redundancy_term(rects[p], rects[q])));
      known.met(p, q, false, true);
    }
    neighbours[p] = {};
    keys[p] = sets[p].redundancy();
  }
  return IndexedMaxHeap(keys, order);
}

// One pop, out of line: WebAssembly engines switch to optimised code on a function's next
// call (V8 has no on-stack replacement for it), so the work lives in a function called once
// a pop rather than in one long loop.
template <class Known>
[[gnu::noinline]] void GreedyLoop<Known>::pop() {
  const uint32_t p = heap_.pop();
  np_.clear();
  for (const NeighbourSet::Entry& e : sets_[p].entries) np_.push_back(e.id);
  sets_[p] = NeighbourSet();
  if (enclosed(rects_, p, np_)) delete_dp(p);
  else kept.push_back(p);
}

// eq. 5: p leaves its neighbours' sets, and overlapping neighbours of p become each other's
// neighbours.
template <class Known>
void GreedyLoop<Known>::delete_dp(uint32_t p) {
  // A popped DP's own set is never read again (kept ones are read as members of others'
  // sets), so only the sets of DPs still in the heap, split_[0, live), are kept up to date.
  split_.clear();
  for (uint32_t q : np_)
    if (heap_.contains(q)) split_.push_back(q);
  const size_t live = split_.size();
  for (uint32_t q : np_)
    if (!heap_.contains(q)) split_.push_back(q);
  // The sets about to be scanned, fetched ahead.
  for (size_t i = 0; i < live; ++i) prefetch(&sets_[split_[i]]);
  // Each pair with a live member is looked at once, from the set of that member (the first
  // one's if both are live).
  for (size_t i = 0; i < live; ++i) {
    const uint32_t q1 = split_[i];
    NeighbourSet& s1 = sets_[q1];
    if (i + 1 < live) {
      prefetch(sets_[split_[i + 1]].entries.data());
      known_.prefetch(split_[i + 1]);
    }
    s1.remove_at(known_.begin(s1, p));
    const auto row = known_.row(q1);
    for (size_t j = i + 1; j < split_.size(); ++j) {
      const uint32_t q2 = split_[j];
      if (row.known(q2)) continue;
      const bool apart = !overlaps(rects_[q1], rects_[q2]);
      known_.met(q1, q2, apart, j < live);
      if (apart) continue;
      const float term = float(redundancy_term(rects_[q1], rects_[q2]));
      s1.add(q2, term);
      if (j < live) sets_[q2].add(q1, term);
    }
  }
  for (size_t i = 0; i < live; ++i) heap_.update(split_[i], sets_[split_[i]].redundancy());
}

template <class Known>
std::vector<uint32_t> simplify_connected(const std::vector<TangentRect>& rects,
                                         std::vector<std::vector<uint32_t>> neighbours,
                                         const std::vector<uint32_t>& order, PopCounter& pops) {
  GreedyLoop<Known> loop(rects, std::move(neighbours), order);
  while (!loop.done()) {
    loop.pop();
    pops.pop();
  }
  return std::move(loop.kept);
}

}  // namespace

std::vector<DifferentialPoint> shrink_rectangles(const std::vector<DifferentialPoint>& dps,
                                                 double shrink) {
  std::vector<DifferentialPoint> out = dps;
  for (DifferentialPoint& d : out) {
    d.a *= 1.0 - shrink;
    d.b *= 1.0 - shrink;
  }
  return out;
}

// Deletions only ever join neighbours of one DP (eq. 5), so DPs of different components of
// the initial neighbour graph never meet: each component is simplified on its own, with a
// working set that stays in cache (a teapot patch, not the whole teapot). Its DPs are
// numbered in breadth-first order from the first, so neighbours sit close in memory (a mesh's
// own vertex order scatters them). The result is that of one heap over all DPs: equal keys
// still pop the lower index of `dps` first.
std::vector<uint32_t> simplify(const std::vector<DifferentialPoint>& dps,
                               std::vector<std::vector<uint32_t>> neighbours,
                               const SimplifyProgress& progress, size_t pair_matrix_limit) {
  if (neighbours.size() != dps.size())
    throw std::invalid_argument("simplify: " + std::to_string(neighbours.size()) + " neighbour sets for " +
                                std::to_string(dps.size()) + " DPs");
  PopCounter pops{progress, 0, dps.size()};
  constexpr uint32_t kUnseen = UINT32_MAX;
  std::vector<uint32_t> local(dps.size(), kUnseen);  // index within its component
  std::vector<uint32_t> kept, members;
  for (uint32_t seed = 0; seed < dps.size(); ++seed) {
    if (local[seed] != kUnseen) continue;
    members.assign(1, seed);
    local[seed] = 0;
    for (size_t k = 0; k < members.size(); ++k)
      for (uint32_t q : neighbours[members[k]])
        if (local[q] == kUnseen) {
          local[q] = 0;
          members.push_back(q);
        }
    std::vector<TangentRect> part(members.size());
    std::vector<std::vector<uint32_t>> part_neighbours(members.size());
    for (uint32_t k = 0; k < members.size(); ++k) local[members[k]] = k;
    for (uint32_t k = 0; k < members.size(); ++k) {
      part[k] = TangentRect(dps[members[k]]);
      part_neighbours[k] = std::move(neighbours[members[k]]);
      for (uint32_t& q : part_neighbours[k]) q = local[q];
    }
    const std::vector<uint32_t> part_kept =
        members.size() <= pair_matrix_limit
            ? simplify_connected<PairMatrix>(part, std::move(part_neighbours), members, pops)
            : simplify_connected<PairStamps>(part, std::move(part_neighbours), members, pops);
    for (uint32_t k : part_kept) kept.push_back(members[k]);
  }
  if (progress) progress(dps.size(), dps.size());
  std::sort(kept.begin(), kept.end());
  return kept;
}

std::vector<uint32_t> simplify_parametric(const std::vector<DifferentialPoint>& dps, int grid,
                                          int ring, double shrink,
                                          const SimplifyProgress& progress) {
  const std::vector<DifferentialPoint> small = shrink_rectangles(dps, shrink);
  return simplify(small, grid_neighbours(small, grid, ring), progress);
}

std::vector<uint32_t> simplify_mesh(const std::vector<DifferentialPoint>& dps, const TriMesh& mesh,
                                    double shrink, const SimplifyProgress& progress) {
  const std::vector<DifferentialPoint> small = shrink_rectangles(dps, shrink);
  return simplify(small, mesh_neighbours(small, mesh), progress);
}

std::vector<uint32_t> simplify_mesh(const std::vector<DifferentialPoint>& dps, const std::vector<uint32_t>& vertices,
                                    const TriMesh& mesh, double shrink) {
  const std::vector<DifferentialPoint> small = shrink_rectangles(dps, shrink);
  return simplify(small, mesh_neighbours(small, vertices, mesh));
}

}  // namespace dp
