#include "cliffhop/planner/lazy_site_source.hpp"

#include <algorithm>

namespace cliffhop::planner {

LazySiteSource::LazySiteSource(std::size_t size, unsigned block_bits)
    : size_(size), bits_(block_bits), mask_((std::size_t{1} << block_bits) - 1) {
  const std::size_t blocks = (size_ >> bits_) + 1;
  blocks_ = std::make_unique<std::atomic<const PlannerSite*>[]>(blocks);
  for (std::size_t b = 0; b < blocks; ++b) blocks_[b].store(nullptr, std::memory_order_relaxed);
}

LazySiteSource::LazySiteSource(LazySiteSource&& other) noexcept
    : size_(other.size_),
      bits_(other.bits_),
      mask_(other.mask_),
      blocks_(std::move(other.blocks_)),
      owned_(std::move(other.owned_)) {
  other.size_ = 0;
}

std::size_t LazySiteSource::sitesMade() const {
  const std::lock_guard<std::mutex> lock(filling_);
  return owned_.size() << bits_;
}

const PlannerSite* LazySiteSource::fill(std::size_t block) const {
  const std::lock_guard<std::mutex> lock(filling_);
  if (const PlannerSite* done = blocks_[block].load(std::memory_order_acquire)) return done;
  const std::size_t first = block << bits_;
  const std::size_t n = std::min(mask_ + 1, size_ - first);
  auto sites = std::make_unique<PlannerSite[]>(mask_ + 1);
  for (std::size_t k = 0; k < n; ++k) sites[k] = make(first + k);
  const PlannerSite* out = sites.get();
  owned_.push_back(std::move(sites));
  blocks_[block].store(out, std::memory_order_release);
  return out;
}

}  // namespace cliffhop::planner
