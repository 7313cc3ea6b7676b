#include "core/animation/detail/factor_cache.h"

#include <algorithm>
#include <atomic>

namespace markerlab {

namespace {

// Generations unique across caches, so that a cache made where another one was is not taken
// for it.
std::uint64_t newGeneration() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

FreeSetFactorCache::FreeSetFactorCache(std::size_t maxEntries)
    : maxEntries_(std::max<std::size_t>(maxEntries, 1)), generation_(newGeneration()) {
  std::size_t slots = 2;
  while (slots < 2 * maxEntries_) slots *= 2, --shift_;
  keys_.assign(slots, 0);
  factors_.assign(slots, nullptr);
}

std::size_t FreeSetFactorCache::slotOf(std::uint64_t freeSet) const {
  // Fibonacci hashing: the free sets of one solve differ in a few bits anywhere.
  std::size_t slot = static_cast<std::size_t>((freeSet * 0x9E3779B97F4A7C15ULL) >> shift_);
  while (factors_[slot] && keys_[slot] != freeSet) slot = (slot + 1) & (keys_.size() - 1);
  return slot;
}

const double* FreeSetFactorCache::find(std::uint64_t freeSet) const {
  const double* factor = factors_[slotOf(freeSet)];
  if (factor) ++hits_;
  return factor;
}

bool FreeSetFactorCache::startsOverFor(int nf) const {
  const std::size_t length = static_cast<std::size_t>(nf) * static_cast<std::size_t>(nf);
  return filled_.size() >= maxEntries_ || (used_ + length > kChunk && chunk_ + 1 == kMaxChunks);
}

double* FreeSetFactorCache::insert(std::uint64_t freeSet, int nf) {
  const std::size_t length = static_cast<std::size_t>(nf) * static_cast<std::size_t>(nf);
  if (startsOverFor(nf)) clear();
  ++misses_;
  if (chunks_.empty() || used_ + length > kChunk) {
    if (!chunks_.empty()) ++chunk_, used_ = 0;
    if (chunk_ == chunks_.size())
      chunks_.push_back(std::make_unique_for_overwrite<double[]>(kChunk));
  }
  double* factor = chunks_[chunk_].get() + used_;
  used_ += length;
  const std::size_t slot = slotOf(freeSet);
  keys_[slot] = freeSet;
  factors_[slot] = factor;
  filled_.push_back(slot);
  return factor;
}

void FreeSetFactorCache::clear() {
  for (std::size_t slot : filled_) factors_[slot] = nullptr;
  filled_.clear();
  chunk_ = 0;
  used_ = 0;
  generation_ = newGeneration();
}

}  // namespace markerlab
