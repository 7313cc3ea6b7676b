#pragma once
// Internal to core/animation: the factors of the free sets the box QP has seen (box_qp.h).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace markerlab {

// Cholesky factors of the free-set blocks of one matrix H, keyed by the free set (a bit per
// variable, so at most 64 variables). The factor of a free set is a pure function of H and
// the set, so a factor taken from here is the very one a fresh factorisation would give.
// Each entry is the factor as choleskyRowsOf leaves it.
class FreeSetFactorCache {
 public:
  static constexpr int kMaxVariables = 64;
  explicit FreeSetFactorCache(std::size_t maxEntries = 512);
  const double* find(std::uint64_t freeSet) const;
  // Storage for the factor of a free set not yet cached (nf * nf doubles), valid until the
  // next insert or clear. When full, the cache starts over: entries are only ever a speed-up,
  // never part of the answer.
  double* insert(std::uint64_t freeSet, int nf);
  // Whether insert(., nf) would start over (and so reuse the storage of every entry).
  bool startsOverFor(int nf) const;
  void clear();
  // Changes at every clear, and differs between caches: a factor kept from before is of this
  // cache's matrix only while its generation stays (the solver clears a cache when the matrix
  // changes).
  std::uint64_t generation() const { return generation_; }
  std::size_t size() const { return filled_.size(); }
  long long hits() const { return hits_; }
  long long misses() const { return misses_; }

 private:
  std::size_t slotOf(std::uint64_t freeSet) const;
  // An open-addressing table (linear probing, at most half full) from free set to its factor,
  // in chunks of kChunk doubles that are kept when the cache starts over: once the cache has
  // filled the first time, a new factor costs no allocation. It starts over at maxEntries
  // factors or kMaxChunks chunks: each solver keeps two caches, and memory that is touched
  // for the first time costs a page fault (at 8 MB each, 4 600 more on the virtual study).
  static constexpr std::size_t kChunk = 8192;  // a factor of 64 variables fits
  // 2 MB: more buys no hits on the virtual study's takes (only the bench's replayed frames).
  static constexpr std::size_t kMaxChunks = 32;
  std::vector<std::uint64_t> keys_;
  std::vector<double*> factors_;     // null: a free slot
  std::vector<std::size_t> filled_;  // the slots in use
  std::vector<std::unique_ptr<double[]>> chunks_;
  std::size_t chunk_ = 0, used_ = 0;  // where the next factor goes: chunks_[chunk_] + used_
  std::size_t maxEntries_;
  int shift_ = 63;
  std::uint64_t generation_ = 0;
  mutable long long hits_ = 0;
  long long misses_ = 0;
};

}  // namespace markerlab
