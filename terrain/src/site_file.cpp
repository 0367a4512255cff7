#include "cliffhop/terrain/site_file.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <type_traits>

#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"

namespace cliffhop::terrain {

namespace {

constexpr char kMagic[16] = {'C', 'L', 'I', 'F', 'F', 'H', 'O',  'P',
                             '-', 'S', 'I', 'T', 'E', 'S', '\n', '\0'};
constexpr std::uint32_t kEndianTag = 0x01020304U;
constexpr std::size_t kHeaderBytes = 16 + 4 + 4 + 8 + 8;
static_assert(std::endian::native == std::endian::little, "the site file is little-endian");

// The fingerprint of a byte stream, fed in pieces: four lanes of multiply-xor over 8-byte
// words (eight times the speed of FNV-1a's byte at a time, which took a tenth of a second over
// the 112 MB site file of a kilometre of cliff), then the lanes, the length and the last bytes.
class Fingerprint {
 public:
  void add(const char* p, std::size_t n) {
    total_ += n;
    if (tail_n_ > 0) {
      const std::size_t k = std::min(n, kBlock - tail_n_);
      std::memcpy(tail_.data() + tail_n_, p, k);
      tail_n_ += k;
      p += k;
      n -= k;
      if (tail_n_ < kBlock) return;
      mix(tail_.data());
      tail_n_ = 0;
    }
    for (; n >= kBlock; p += kBlock, n -= kBlock) mix(p);
    std::memcpy(tail_.data(), p, n);
    tail_n_ = n;
  }
  [[nodiscard]] std::uint64_t value() const {
    std::uint64_t h = total_ * kPrime;
    for (const std::uint64_t l : lane_) h = avalanche((h ^ l) * kPrime);
    for (std::size_t i = 0; i < tail_n_; ++i) {
      h = (h ^ static_cast<unsigned char>(tail_[i])) * kPrime;
    }
    return avalanche(h);
  }

 private:
  static constexpr std::size_t kBlock = 32;
  static constexpr std::uint64_t kPrime = 0x9E3779B97F4A7C15ULL;
  static std::uint64_t avalanche(std::uint64_t h) { return h ^ (h >> 31U); }
  void mix(const char* block) {
    for (std::size_t k = 0; k < 4; ++k) {
      std::uint64_t w = 0;
      std::memcpy(&w, block + 8 * k, sizeof(w));
      lane_[k] = avalanche((lane_[k] ^ w) * kPrime);
    }
  }
  std::array<std::uint64_t, 4> lane_{0x243F6A8885A308D3ULL, 0x13198A2E03707344ULL,
                                     0xA4093822299F31D0ULL, 0x082EFA98EC4E6C89ULL};
  std::array<char, kBlock> tail_{};
  std::size_t tail_n_{0};
  std::uint64_t total_{0};
};

class Writer {
 public:
  template <class T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void putString(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  void putBytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// Reads the payload from a stream a chunk at a time, fingerprinting what it reads: a site file
// is never held whole in memory beside the sites decoded from it.
class Reader {
 public:
  Reader(std::istream& in, std::uint64_t size, const std::string& name)
      : in_(in), size_(size), left_(size), unread_(size), name_(name) {}
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  double finite(const char* what) {
    const auto v = get<double>();
    if (!std::isfinite(v)) bad(std::string(what) + " is not a finite number");
    return v;
  }
  std::string getString() {
    const auto n = get<std::uint32_t>();
    if (n > 4096) bad("a name is too long");
    return {take(n), n};
  }
  const char* take(std::size_t n) {
    if (n > left_) bad("ends early");
    if (end_ - pos_ < n) refill(n);
    const char* p = buf_.data() + pos_;
    pos_ += n;
    left_ -= n;
    return p;
  }
  // Payload bytes not yet taken, as the header counts them.
  [[nodiscard]] std::uint64_t left() const { return left_; }
  // Reads what is left of the payload, for its fingerprint.
  void drain() {
    while (unread_ > 0 && in_) {
      pos_ = end_ = 0;
      refill(0);
      if (end_ == 0) break;
    }
  }
  // The payload's fingerprint, once it has all been read.
  [[nodiscard]] std::uint64_t fingerprint() const { return hash_.value(); }
  [[nodiscard]] bool complete() const { return unread_ == 0; }
  [[noreturn]] void bad(const std::string& what) const {
    throw InputError("is not a valid cliffhop site file: " + what, "", name_);
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 22U;
  void refill(std::size_t n) {
    const std::size_t kept = end_ - pos_;
    if (kept > 0 && pos_ > 0) std::memmove(buf_.data(), buf_.data() + pos_, kept);
    pos_ = 0;
    end_ = kept;
    if (buf_.size() < std::max(n, kChunk)) buf_.resize(std::max(n, kChunk));
    const auto want =
        static_cast<std::size_t>(std::min<std::uint64_t>(unread_, buf_.size() - end_));
    in_.read(buf_.data() + end_, static_cast<std::streamsize>(want));
    const auto got = static_cast<std::size_t>(in_.gcount());
    hash_.add(buf_.data() + end_, got);
    end_ += got;
    unread_ -= got;
    if (end_ < n) {
      throw InputError("is truncated: its header says " + std::to_string(size_) +
                           " bytes of data, it ends after " + std::to_string(size_ - unread_),
                       "", name_);
    }
  }

  std::istream& in_;
  std::uint64_t size_;    // payload bytes, as the header says
  std::uint64_t left_;    // not yet taken
  std::uint64_t unread_;  // not yet read from the stream
  const std::string& name_;
  std::vector<char> buf_;
  std::size_t pos_{0}, end_{0};
  Fingerprint hash_;
};

}  // namespace

std::uint64_t fileFingerprint(std::string_view bytes) {
  Fingerprint f;
  f.add(bytes.data(), bytes.size());
  return f.value();
}

std::filesystem::path siteFilePath(const std::filesystem::path& octree_path) {
  std::filesystem::path p = octree_path;
  p.replace_extension(".sites");
  return p;
}

std::string encodeSiteFile(const SiteFileContents& c) {
  Writer w;
  w.put(c.resolution);
  w.put(c.octree_bytes);
  w.put(c.octree_fingerprint);
  w.put(c.params.spacing);
  w.put(c.params.footprint);
  w.put(c.params.min_holding_force);
  w.put(c.params.normal_radius);
  w.put(static_cast<std::int32_t>(c.params.rating_spines));
  w.put(static_cast<std::int32_t>(c.params.rating_resamples));
  w.put(static_cast<std::int32_t>(c.params.rating_seed));
  w.put(static_cast<std::uint32_t>(c.classes.size()));
  for (const auto& k : c.classes) {
    w.putString(k.name);
    const WmParams& m = k.micro;
    for (double v :
         {m.fractal_dimension, m.roughness, m.sample_length, m.gamma, m.smallest_wavelength}) {
      w.put(v);
    }
    w.put(static_cast<std::int32_t>(m.ridges));
    w.put(static_cast<std::int32_t>(m.seed));
    const GripRating& r = k.rating;
    w.put(static_cast<std::int32_t>(r.spines));
    w.put(static_cast<std::int32_t>(r.simulated));
    for (double v : {r.engaged_fraction, r.engaged_mean, r.engaged_std, r.engaged_p05,
                     r.spine_force_mean, r.drag_distance_mean, r.force_mean, r.force_std,
                     r.force_p05, r.shear_capacity, r.pull_off_capacity, r.friction}) {
      w.put(v);
    }
  }
  const HeightField& hf = c.height_field;
  w.put(static_cast<std::uint8_t>(hf.empty() ? 0 : 1));
  if (!hf.empty()) {
    w.put(hf.x0());
    w.put(hf.z0());
    w.put(hf.spacing());
    w.put(static_cast<std::int32_t>(hf.nx()));
    w.put(static_cast<std::int32_t>(hf.nz()));
    w.putBytes(hf.heights().data(), hf.heights().size() * sizeof(float));
  }
  w.put(static_cast<std::uint64_t>(c.sites.size()));
  for (const auto& s : c.sites) {
    for (int i = 0; i < 3; ++i) w.put(s.position[i]);
    for (int i = 0; i < 3; ++i) w.put(s.normal[i]);
    w.put(s.region);
  }
  const std::string payload = std::move(w.str());
  Writer h;
  h.putBytes(kMagic, sizeof(kMagic));
  h.put(kSiteFileVersion);
  h.put(kEndianTag);
  h.put(static_cast<std::uint64_t>(payload.size()));
  h.put(fileFingerprint(payload));
  h.str() += payload;
  return std::move(h.str());
}

namespace {

// The payload's contents, read by \p r.
SiteFileContents decodePayload(Reader& r) {
  SiteFileContents c;
  c.resolution = r.finite("the resolution");
  if (!(c.resolution > 0.0)) r.bad("the resolution is not > 0");
  c.octree_bytes = r.get<std::uint64_t>();
  c.octree_fingerprint = r.get<std::uint64_t>();
  c.params.spacing = r.finite("the site spacing");
  c.params.footprint = r.finite("the footprint");
  c.params.min_holding_force = r.finite("min_holding_force_n");
  c.params.normal_radius = r.finite("normal_radius_m");
  c.params.rating_spines = r.get<std::int32_t>();
  c.params.rating_resamples = r.get<std::int32_t>();
  c.params.rating_seed = r.get<std::int32_t>();
  const auto n_classes = r.get<std::uint32_t>();
  if (n_classes > 65536) r.bad("too many region classes");
  for (std::uint32_t i = 0; i < n_classes; ++i) {
    RegionClass k;
    k.name = r.getString();
    WmParams& m = k.micro;
    m.fractal_dimension = r.finite("a fractal dimension");
    m.roughness = r.finite("a roughness");
    m.sample_length = r.finite("a sample length");
    m.gamma = r.finite("a gamma");
    m.smallest_wavelength = r.finite("a smallest wavelength");
    m.ridges = r.get<std::int32_t>();
    m.seed = r.get<std::int32_t>();
    GripRating& g = k.rating;
    g.spines = r.get<std::int32_t>();
    g.simulated = r.get<std::int32_t>();
    for (double* v : {&g.engaged_fraction, &g.engaged_mean, &g.engaged_std, &g.engaged_p05,
                      &g.spine_force_mean, &g.drag_distance_mean, &g.force_mean, &g.force_std,
                      &g.force_p05, &g.shear_capacity, &g.pull_off_capacity, &g.friction}) {
      *v = r.finite("a rating");
    }
    c.classes.push_back(std::move(k));
  }
  if (r.get<std::uint8_t>() != 0) {
    const double x0 = r.finite("the height field origin");
    const double z0 = r.finite("the height field origin");
    const double spacing = r.finite("the height field spacing");
    const auto nx = r.get<std::int32_t>();
    const auto nz = r.get<std::int32_t>();
    if (!(spacing > 0.0) || nx < 2 || nz < 2) r.bad("a bad height field grid");
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz);
    if (n > r.left() / sizeof(float)) r.bad("ends early");
    std::vector<float> h(n);
    constexpr std::size_t kPiece = std::size_t{1} << 18U;  // heights read at a time
    for (std::size_t at = 0; at < n; at += kPiece) {
      const std::size_t k = std::min(kPiece, n - at);
      std::memcpy(h.data() + at, r.take(k * sizeof(float)), k * sizeof(float));
    }
    for (float v : h) {
      if (!std::isfinite(v)) r.bad("a height is not a finite number");
    }
    c.height_field = HeightField(x0, z0, spacing, nx, nz, std::move(h));
  }
  const auto n_sites = r.get<std::uint64_t>();
  constexpr std::size_t kSiteBytes = 6 * sizeof(double) + sizeof(std::uint16_t);
  if (n_sites > r.left() / kSiteBytes) r.bad("ends early");
  c.sites.reserve(static_cast<std::size_t>(n_sites));
  for (std::uint64_t k = 0; k < n_sites; ++k) {
    Eigen::Vector3d position, normal;
    for (int i = 0; i < 3; ++i) position[i] = r.finite("a site position");
    for (int i = 0; i < 3; ++i) normal[i] = r.finite("a site normal");
    if (std::abs(normal.norm() - 1.0) > 1e-6) r.bad("a site normal is not a unit vector");
    const auto region = r.get<std::uint16_t>();
    if (region >= c.classes.size()) r.bad("a site names a region class that does not exist");
    c.sites.push_back(makeSite(position, normal, region, c.classes, c.params));
    c.sites.back().normal = normal;  // as written, not normalised once more
  }
  if (r.left() != 0) r.bad("trailing data");
  return c;
}

SiteFileContents decodeStream(std::istream& in, const std::string& name) {
  char header[kHeaderBytes];
  in.read(header, kHeaderBytes);
  const auto got = static_cast<std::size_t>(in.gcount());
  const auto bad = [&](const std::string& what) {
    throw InputError("is not a valid cliffhop site file: " + what, "", name);
  };
  if (got < sizeof(kMagic) || std::memcmp(header, kMagic, sizeof(kMagic)) != 0) {
    bad("it does not start with the cliffhop site-file magic");
  }
  if (got < kHeaderBytes) bad("ends early");
  const auto field = [&](std::size_t at, auto v) {
    std::memcpy(&v, header + at, sizeof(v));
    return v;
  };
  const auto version = field(16, std::uint32_t{});
  if (version != kSiteFileVersion) {
    bad("version " + std::to_string(version) + ", this build reads version " +
        std::to_string(kSiteFileVersion));
  }
  if (field(20, std::uint32_t{}) != kEndianTag) bad("wrong byte order");
  const auto size = field(24, std::uint64_t{});
  const auto sum = field(32, std::uint64_t{});
  Reader r(in, size, name);
  SiteFileContents c;
  try {
    c = decodePayload(r);
  } catch (const InputError&) {
    // A flipped bit is a corrupt file before it is a bad value.
    r.drain();
    if (r.complete() && r.fingerprint() != sum) {
      throw InputError("is corrupt: its checksum does not match its data", "", name);
    }
    throw;
  }
  if (in.peek() != std::char_traits<char>::eof()) {
    throw InputError(
        "has trailing data after the " + std::to_string(size) + " bytes of data its header says",
        "", name);
  }
  if (r.fingerprint() != sum) {
    throw InputError("is corrupt: its checksum does not match its data", "", name);
  }
  return c;
}

}  // namespace

SiteFileContents decodeSiteFile(const std::string& bytes, const std::string& name) {
  std::istringstream in(bytes, std::ios::in | std::ios::binary);
  return decodeStream(in, name);
}

void writeSiteFile(const SiteFileContents& contents, const std::filesystem::path& path) {
  const std::string bytes = encodeSiteFile(contents);
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      },
      std::ios::out | std::ios::binary);
}

SiteFileContents readSiteFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("is a directory, not a site file", "", path.string());
  }
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) throw InputError("no such site file (or it cannot be read)", "", path.string());
  return decodeStream(in, path.string());
}

}  // namespace cliffhop::terrain
