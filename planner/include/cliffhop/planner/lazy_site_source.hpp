#pragma once
/// \file lazy_site_source.hpp
/// A site source whose planner sites are made block by block, when a site of the block is first
/// asked for: a climb of 20 m up a kilometre of cliff, or the paper's gait up a 254 m flat wall
/// with a site every centimetre (8.9 million), pays for the sites it looks at, not for every
/// site of the wall.

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "cliffhop/planner/site_source.hpp"

namespace cliffhop::planner {

/// Sites \f$0 \ldots n-1\f$, each made by \ref make on first use, in blocks of
/// \f$2^{\text{block\_bits}}\f$ consecutive indices. A site, once made, stays where it is (the
/// references \ref site returns stay valid). Safe to read from several threads.
class LazySiteSource : public SiteSource {
 public:
  [[nodiscard]] std::size_t size() const final { return size_; }
  [[nodiscard]] const PlannerSite& site(std::size_t i) const final {
    const PlannerSite* b = blocks_[i >> bits_].load(std::memory_order_acquire);
    if (b == nullptr) b = fill(i >> bits_);
    return b[i & mask_];
  }
  /// Sites made so far (for reports of memory).
  [[nodiscard]] std::size_t sitesMade() const;

 protected:
  LazySiteSource(std::size_t size, unsigned block_bits);
  /// Moves the blocks made; not while another thread reads \p other.
  LazySiteSource(LazySiteSource&& other) noexcept;
  LazySiteSource& operator=(LazySiteSource&&) = delete;
  LazySiteSource(const LazySiteSource&) = delete;
  LazySiteSource& operator=(const LazySiteSource&) = delete;
  ~LazySiteSource() override = default;

  /// Planner site \p i (called once per site, under a lock).
  [[nodiscard]] virtual PlannerSite make(std::size_t i) const = 0;

 private:
  const PlannerSite* fill(std::size_t block) const;

  std::size_t size_{0};
  unsigned bits_{0};
  std::size_t mask_{0};
  std::unique_ptr<std::atomic<const PlannerSite*>[]> blocks_;
  mutable std::mutex filling_;
  mutable std::vector<std::unique_ptr<PlannerSite[]>> owned_;
};

}  // namespace cliffhop::planner
