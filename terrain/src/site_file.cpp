#include "cliffhop/terrain/site_file.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <type_traits>

#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"
#include "read_file.hpp"

namespace cliffhop::terrain {

namespace {

constexpr char kMagic[16] = {'C', 'L', 'I', 'F', 'F', 'H', 'O',  'P',
                             '-', 'S', 'I', 'T', 'E', 'S', '\n', '\0'};
constexpr std::uint32_t kEndianTag = 0x01020304U;
constexpr std::size_t kHeaderBytes = 16 + 4 + 4 + 8 + 8;
static_assert(std::endian::native == std::endian::little, "the site file is little-endian");

/// FNV-1a, 64 bits.
std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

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

class Reader {
 public:
  Reader(const std::string& b, std::size_t pos, const std::string& name)
      : b_(b), pos_(pos), name_(name) {}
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
    if (b_.size() - pos_ < n) bad("ends early");
    const char* p = b_.data() + pos_;
    pos_ += n;
    return p;
  }
  [[nodiscard]] std::size_t left() const { return b_.size() - pos_; }
  [[noreturn]] void bad(const std::string& what) const {
    throw InputError("is not a valid cliffhop site file: " + what, "", name_);
  }

 private:
  const std::string& b_;
  std::size_t pos_;
  const std::string& name_;
};

}  // namespace

std::filesystem::path siteFilePath(const std::filesystem::path& octree_path) {
  std::filesystem::path p = octree_path;
  p.replace_extension(".sites");
  return p;
}

std::string encodeSiteFile(const SiteFileContents& c) {
  Writer w;
  w.put(c.resolution);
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
    for (double v : {s.slope, s.engaged_mean, s.force_mean, s.force_std, s.force_p05,
                     s.shear_capacity, s.pull_off_capacity, s.weight_capacity}) {
      w.put(v);
    }
    w.put(s.region);
    w.put(static_cast<std::uint8_t>(s.usable ? 1 : 0));
    w.put(std::uint8_t{0});
  }
  const std::string payload = std::move(w.str());
  Writer h;
  h.putBytes(kMagic, sizeof(kMagic));
  h.put(kSiteFileVersion);
  h.put(kEndianTag);
  h.put(static_cast<std::uint64_t>(payload.size()));
  h.put(fnv1a(payload.data(), payload.size()));
  h.str() += payload;
  return std::move(h.str());
}

SiteFileContents decodeSiteFile(const std::string& bytes, const std::string& name) {
  Reader hr(bytes, 0, name);
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    hr.bad("it does not start with the cliffhop site-file magic");
  }
  (void)hr.take(sizeof(kMagic));
  const auto version = hr.get<std::uint32_t>();
  if (version != kSiteFileVersion) {
    hr.bad("version " + std::to_string(version) + ", this build reads version " +
           std::to_string(kSiteFileVersion));
  }
  if (hr.get<std::uint32_t>() != kEndianTag) hr.bad("wrong byte order");
  const auto size = hr.get<std::uint64_t>();
  const auto sum = hr.get<std::uint64_t>();
  if (size != bytes.size() - kHeaderBytes) {
    throw InputError("is truncated or has trailing data: its header says " + std::to_string(size) +
                         " bytes of data, it has " + std::to_string(bytes.size() - kHeaderBytes),
                     "", name);
  }
  if (fnv1a(bytes.data() + kHeaderBytes, bytes.size() - kHeaderBytes) != sum) {
    throw InputError("is corrupt: its checksum does not match its data", "", name);
  }
  Reader r(bytes, kHeaderBytes, name);
  SiteFileContents c;
  c.resolution = r.finite("the resolution");
  if (!(c.resolution > 0.0)) r.bad("the resolution is not > 0");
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
    std::memcpy(h.data(), r.take(n * sizeof(float)), n * sizeof(float));
    for (float v : h) {
      if (!std::isfinite(v)) r.bad("a height is not a finite number");
    }
    c.height_field = HeightField(x0, z0, spacing, nx, nz, std::move(h));
  }
  const auto n_sites = r.get<std::uint64_t>();
  constexpr std::size_t kSiteBytes = 14 * sizeof(double) + 4;
  if (n_sites > r.left() / kSiteBytes) r.bad("ends early");
  c.sites.resize(static_cast<std::size_t>(n_sites));
  for (auto& s : c.sites) {
    for (int i = 0; i < 3; ++i) s.position[i] = r.finite("a site position");
    for (int i = 0; i < 3; ++i) s.normal[i] = r.finite("a site normal");
    if (std::abs(s.normal.norm() - 1.0) > 1e-6) r.bad("a site normal is not a unit vector");
    for (double* v : {&s.slope, &s.engaged_mean, &s.force_mean, &s.force_std, &s.force_p05,
                      &s.shear_capacity, &s.pull_off_capacity}) {
      *v = r.finite("a site value");
    }
    s.weight_capacity = r.get<double>();  // +inf: borne by the rock
    if (std::isnan(s.weight_capacity)) r.bad("a site's weight capacity is not a number");
    s.region = r.get<std::uint16_t>();
    if (s.region >= c.classes.size()) r.bad("a site names a region class that does not exist");
    s.usable = r.get<std::uint8_t>() != 0;
    (void)r.get<std::uint8_t>();
  }
  if (r.left() != 0) r.bad("trailing data");
  return c;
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
  return decodeSiteFile(detail::readWholeFile(path, "site file"), path.string());
}

}  // namespace cliffhop::terrain
