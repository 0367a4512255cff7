#pragma once
/// \file random.hpp
/// Fast, reproducible random numbers: SplitMix64 (seeding), xoshiro256** (the workhorse), the
/// bit trick that turns 64 random bits into a double in [1, 2), and block generators seeded from
/// (seed, stream key, block index) so that a computation split into fixed-size blocks gives the
/// same numbers whichever thread runs which block.
///
/// It lives in core because every module that samples needs it: terrain (random phases of the
/// fractal surface, spine draws), dynamics (perturbed hops) and planner (Monte Carlo).
///
/// References: S. Vigna, splitmix64.c and D. Blackman, S. Vigna, xoshiro256starstar.c
/// (prng.di.unimi.it), both public domain; the algorithms below are transcribed exactly.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace cliffhop {

/// SplitMix64 (Steele, Lea, Flood 2014, in Vigna's form): a 64-bit counter passed through a
/// strong mixer. Used to seed other generators; every seed, 0 included, is good.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;

  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}

  /// The next output (reference splitmix64.c `next()`).
  constexpr std::uint64_t operator()() noexcept {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  static constexpr std::uint64_t min() noexcept { return 0; }
  static constexpr std::uint64_t max() noexcept {
    return std::numeric_limits<std::uint64_t>::max();
  }

 private:
  std::uint64_t state_;
};

/// The SplitMix64 output mixer on its own: a bijection of 64-bit words that turns nearby
/// inputs (0, 1, 2, ...) into unrelated outputs.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// xoshiro256** 1.0 (Blackman & Vigna 2018): 256 bits of state, period 2^256 - 1, passes
/// BigCrush; about 1 ns a draw. Satisfies std::uniform_random_bit_generator.
class Xoshiro256StarStar {
 public:
  using result_type = std::uint64_t;

  /// The state \p s as is; it must not be all zero (the one state that stays zero).
  explicit constexpr Xoshiro256StarStar(const std::array<std::uint64_t, 4>& s) noexcept : s_(s) {}

  /// The state filled by four SplitMix64 outputs of \p seed, as the reference recommends.
  explicit constexpr Xoshiro256StarStar(std::uint64_t seed) noexcept : s_{} {
    SplitMix64 sm(seed);
    for (auto& w : s_) w = sm();
  }

  /// The next output (reference xoshiro256starstar.c `next()`).
  constexpr std::uint64_t operator()() noexcept {
    const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = std::rotl(s_[3], 45);
    return result;
  }

  [[nodiscard]] constexpr const std::array<std::uint64_t, 4>& state() const noexcept { return s_; }

  static constexpr std::uint64_t min() noexcept { return 0; }
  static constexpr std::uint64_t max() noexcept {
    return std::numeric_limits<std::uint64_t>::max();
  }

 private:
  std::array<std::uint64_t, 4> s_;
};

/// A double uniform on [1, 2) from the top 52 bits of \p bits, put under the exponent of 1.0:
/// one OR and no multiply, so a loop of them vectorises. All 2^52 doubles of [1, 2) are
/// equally likely.
[[nodiscard]] constexpr double uniform12(std::uint64_t bits) noexcept {
  return std::bit_cast<double>((bits >> 12) | 0x3ff0000000000000ULL);
}

/// A double uniform on [0, 1) (multiples of 2^-52): \ref uniform12 minus one, exact.
[[nodiscard]] constexpr double uniform01(std::uint64_t bits) noexcept {
  return uniform12(bits) - 1.0;
}

/// A double uniform on [0, 1) with 53 random bits (multiples of 2^-53), the usual shift and
/// multiply.
[[nodiscard]] constexpr double uniform01Fine(std::uint64_t bits) noexcept {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

/// The seed of block \p block of the stream \p stream under the user's \p seed: three
/// SplitMix64 rounds, so that neighbouring seeds, streams and blocks give unrelated
/// generators. The same (seed, stream, block) always gives the same generator, whichever
/// thread asks for it.
[[nodiscard]] constexpr std::uint64_t blockSeed(std::uint64_t seed, std::uint64_t stream,
                                                std::uint64_t block) noexcept {
  SplitMix64 a(seed);
  SplitMix64 b(a() ^ stream);
  SplitMix64 c(b() ^ block);
  return c();
}

/// The xoshiro256** generator of block \p block of stream \p stream under \p seed.
[[nodiscard]] constexpr Xoshiro256StarStar blockGenerator(std::uint64_t seed, std::uint64_t stream,
                                                          std::uint64_t block) noexcept {
  return Xoshiro256StarStar(blockSeed(seed, stream, block));
}

/// \p Lanes independent xoshiro256** generators stored lane by lane (structure of arrays), so
/// that one step of all lanes is a loop the compiler turns into SIMD code (the *5 and *9 are
/// written as shifts and adds: SSE2 has no 64-bit vector multiply). Lane l is exactly the
/// generator Xoshiro256StarStar(SplitMix64 outputs 4l..4l+3 of \p seed).
template <std::size_t Lanes>
class Xoshiro256StarStarLanes {
 public:
  static constexpr std::size_t kLanes = Lanes;

  explicit constexpr Xoshiro256StarStarLanes(std::uint64_t seed) noexcept {
    SplitMix64 sm(seed);
    for (std::size_t l = 0; l < Lanes; ++l) {
      s0_[l] = sm();
      s1_[l] = sm();
      s2_[l] = sm();
      s3_[l] = sm();
    }
  }

  /// One draw of every lane into \p out.
  constexpr void next(std::uint64_t* out) noexcept {
    for (std::size_t l = 0; l < Lanes; ++l) {
      const std::uint64_t x5 = (s1_[l] << 2) + s1_[l];
      const std::uint64_t r = (x5 << 7) | (x5 >> 57);
      out[l] = (r << 3) + r;
      const std::uint64_t t = s1_[l] << 17;
      s2_[l] ^= s0_[l];
      s3_[l] ^= s1_[l];
      s1_[l] ^= s2_[l];
      s0_[l] ^= s3_[l];
      s2_[l] ^= t;
      s3_[l] = (s3_[l] << 45) | (s3_[l] >> 19);
    }
  }

  /// Add \p n draws of every lane, each as a double in [1, 2), to \p acc (one sum per lane).
  constexpr void addUniform12(double* acc, int n) noexcept {
    for (int i = 0; i < n; ++i) {
      for (std::size_t l = 0; l < Lanes; ++l) {
        const std::uint64_t x5 = (s1_[l] << 2) + s1_[l];
        const std::uint64_t r = (x5 << 7) | (x5 >> 57);
        const std::uint64_t bits = (r << 3) + r;
        const std::uint64_t t = s1_[l] << 17;
        s2_[l] ^= s0_[l];
        s3_[l] ^= s1_[l];
        s1_[l] ^= s2_[l];
        s0_[l] ^= s3_[l];
        s2_[l] ^= t;
        s3_[l] = (s3_[l] << 45) | (s3_[l] >> 19);
        acc[l] += std::bit_cast<double>((bits >> 12) | 0x3ff0000000000000ULL);
      }
    }
  }

  /// One draw of lane \p l only (the other lanes do not move).
  constexpr std::uint64_t nextLane(std::size_t l) noexcept {
    const std::uint64_t x5 = (s1_[l] << 2) + s1_[l];
    const std::uint64_t r = (x5 << 7) | (x5 >> 57);
    const std::uint64_t t = s1_[l] << 17;
    s2_[l] ^= s0_[l];
    s3_[l] ^= s1_[l];
    s1_[l] ^= s2_[l];
    s0_[l] ^= s3_[l];
    s2_[l] ^= t;
    s3_[l] = (s3_[l] << 45) | (s3_[l] >> 19);
    return (r << 3) + r;
  }

  /// Lane \p l as a scalar generator in its current state.
  [[nodiscard]] constexpr Xoshiro256StarStar lane(std::size_t l) const noexcept {
    return Xoshiro256StarStar(std::array<std::uint64_t, 4>{s0_[l], s1_[l], s2_[l], s3_[l]});
  }

 private:
  alignas(64) std::array<std::uint64_t, Lanes> s0_{};
  alignas(64) std::array<std::uint64_t, Lanes> s1_{};
  alignas(64) std::array<std::uint64_t, Lanes> s2_{};
  alignas(64) std::array<std::uint64_t, Lanes> s3_{};
};

}  // namespace cliffhop
