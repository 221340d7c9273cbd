#include "pcd_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "haf_grasp/io/cloud_io.hpp"

namespace haf_grasp {
namespace pcd {
namespace {

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
  throw CloudReadError(CloudReadError::Code::kCorrupt, path + ": " + what);
}

// What the header declares (PCD v0.7).
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long width = -1, height = -1, points = -1;
  std::string data;
  std::uint64_t point_step = 0;
  std::vector<std::uint64_t> offsets;  // byte offset of each field within a binary point
  std::size_t xyz[3] = {0, 0, 0};      // field index of x, y, z
};

void parseHeaderLine(const std::string& path, const std::string& line, PcdHeader& h) {
  for (unsigned char ch : line)
    if (ch < 9 || (ch > 13 && ch < 32) || ch > 126) corrupt(path, "not a PCD file (binary header)");
  std::istringstream ls(line);
  std::string key, tok;
  ls >> key;
  if (key == "VERSION" || key == "VIEWPOINT") return;
  if (key == "FIELDS") {
    while (ls >> tok) h.fields.push_back(tok);
  } else if (key == "SIZE" || key == "COUNT") {
    auto& dst = key == "SIZE" ? h.sizes : h.counts;
    int v;
    while (ls >> v) dst.push_back(v);
    if (!ls.eof()) corrupt(path, "bad " + key + " line");
  } else if (key == "TYPE") {
    while (ls >> tok) {
      if (tok.size() != 1 || std::string("FIU").find(tok[0]) == std::string::npos)
        corrupt(path, "bad TYPE '" + tok + "'");
      h.types.push_back(tok[0]);
    }
  } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
    long v = -1;
    if (!(ls >> v) || v < 0) corrupt(path, "bad " + key + " line");
    (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
  } else if (key == "DATA") {
    if (!(ls >> h.data)) corrupt(path, "bad DATA line");
  } else {
    corrupt(path, "not a PCD file (unknown header line '" + key + "')");
  }
}

PcdHeader readHeader(const std::string& path, std::istream& in) {
  PcdHeader h;
  std::string line;
  constexpr std::size_t kMaxHeader = 1 << 16;
  std::size_t header_bytes = 0;
  while (h.data.empty()) {
    if (!std::getline(in, line)) corrupt(path, "not a PCD file (no DATA line)");
    header_bytes += line.size() + 1;
    if (header_bytes > kMaxHeader) corrupt(path, "not a PCD file (header too long)");
    const bool had_cr = !line.empty() && line.back() == '\r';
    if (had_cr) line.pop_back();
    // PCL's reader dereferences null on a header line that is only a carriage return.
    if (had_cr && line.find_first_not_of(" \t") == std::string::npos)
      corrupt(path, "blank header line with a carriage return");
    if (line.empty() || line[0] == '#') continue;
    parseHeaderLine(path, line, h);
  }
  return h;
}

// Field layout, point count and the cloud size limit.
void checkHeader(const std::string& path, PcdHeader& h) {
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    corrupt(path, "unknown DATA format '" + h.data + "'");
  if (h.fields.empty() || h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size())
    corrupt(path, "FIELDS, SIZE and TYPE do not match");
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.counts.size() != h.fields.size()) corrupt(path, "COUNT does not match FIELDS");
  for (const char* f : {"x", "y", "z"}) {
    const auto it = std::find(h.fields.begin(), h.fields.end(), f);
    if (it == h.fields.end()) corrupt(path, std::string("no '") + f + "' field");
    const auto i = static_cast<std::size_t>(it - h.fields.begin());
    if (h.counts[i] != 1)
      corrupt(path, std::string("field '") + f + "' has COUNT " + std::to_string(h.counts[i]) +
                        "; x, y and z need COUNT 1");
  }
  if (h.width < 0) corrupt(path, "no WIDTH");
  if (h.height < 0) h.height = 1;
  if (h.width > 0 && h.height > std::numeric_limits<long>::max() / h.width)
    corrupt(path, "WIDTH * HEIGHT overflows");
  if (h.points < 0) h.points = h.width * h.height;
  if (h.points != h.width * h.height) corrupt(path, "POINTS != WIDTH * HEIGHT");
  if (static_cast<std::uint64_t>(h.points) > kMaxCloudPoints)
    throw CloudReadError(CloudReadError::Code::kTooLarge, path + ": " + std::to_string(h.points) +
                                                              " points, more than the limit of " +
                                                              std::to_string(kMaxCloudPoints));
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const int s = h.sizes[i];
    const bool ok = h.types[i] == 'F' ? (s == 4 || s == 8) : (s == 1 || s == 2 || s == 4 || s == 8);
    if (!ok)
      corrupt(path, "field '" + h.fields[i] + "': TYPE " + h.types[i] + " with SIZE " +
                        std::to_string(s));
    if (h.counts[i] < 1 || h.counts[i] > 1 << 16)
      corrupt(path, "bad COUNT " + std::to_string(h.counts[i]));
    h.offsets.push_back(h.point_step);
    h.point_step += static_cast<std::uint64_t>(s) * static_cast<std::uint64_t>(h.counts[i]);
  }
  if (h.point_step > kMaxPointBytes)
    corrupt(path, "a point of " + std::to_string(h.point_step) + " bytes, more than the limit of " +
                      std::to_string(kMaxPointBytes));
  for (int k = 0; k < 3; ++k) {
    const auto it = std::find(h.fields.begin(), h.fields.end(), std::string(1, char('x' + k)));
    h.xyz[k] = static_cast<std::size_t>(it - h.fields.begin());
  }
}

// A number of the field's type, written as a PCD ascii value: a decimal float or "nan"/"inf"
// for F; a decimal integer within the field's range for I and U.
bool isAsciiValue(const std::string& tok, char type, int size) {
  const char* s = tok.c_str();
  char* end = nullptr;
  errno = 0;
  if (type == 'F') {
    const bool hex = tok.find_first_of("xX") != std::string::npos;
    std::strtod(s, &end);
    return !hex && end == s + tok.size() && !tok.empty();
  }
  const bool digits =
      !tok.empty() &&
      tok.find_first_not_of("0123456789", tok[0] == '-' || tok[0] == '+') == std::string::npos &&
      tok.find_first_of("0123456789") != std::string::npos;
  if (!digits) return false;
  const int bits = 8 * size;
  if (type == 'U') {
    if (tok[0] == '-') return false;
    const unsigned long long v = std::strtoull(s, &end, 10);
    return errno == 0 && (bits == 64 || v <= (1ull << bits) - 1);
  }
  const long long v = std::strtoll(s, &end, 10);
  return errno == 0 && (bits == 64 || (v >= -(1ll << (bits - 1)) && v <= (1ll << (bits - 1)) - 1));
}

// --- values ------------------------------------------------------------------------------

template <class T>
float as(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<float>(v);
}

// One binary value of PCD type `type` ('F', 'I', 'U') and `size` bytes, as float
// (static_cast, as pcl::io converts); the header check allowed only these combinations.
float binaryValue(const std::uint8_t* p, char type, int size) {
  switch (type == 'F' ? size : type == 'I' ? -size : 16 + size) {
    case 4:
      return as<float>(p);
    case 8:
      return as<double>(p);
    case -1:
      return as<std::int8_t>(p);
    case -2:
      return as<std::int16_t>(p);
    case -4:
      return as<std::int32_t>(p);
    case -8:
      return as<std::int64_t>(p);
    case 17:
      return as<std::uint8_t>(p);
    case 18:
      return as<std::uint16_t>(p);
    case 20:
      return as<std::uint32_t>(p);
    case 24:
      return as<std::uint64_t>(p);
  }
  return std::numeric_limits<float>::quiet_NaN();
}

// An ascii value that isAsciiValue() accepted, as float.
float asciiValue(const std::string& tok, char type) {
  if (type == 'F') return static_cast<float>(std::strtod(tok.c_str(), nullptr));
  if (type == 'U') return static_cast<float>(std::strtoull(tok.c_str(), nullptr, 10));
  return static_cast<float>(std::strtoll(tok.c_str(), nullptr, 10));
}

pcl::PointCloud<pcl::PointXYZ> emptyCloudOf(const PcdHeader& h) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(static_cast<std::size_t>(h.points));
  cloud.width = static_cast<std::uint32_t>(h.width);
  cloud.height = static_cast<std::uint32_t>(h.height);
  return cloud;
}

void markDensity(pcl::PointCloud<pcl::PointXYZ>& cloud) {
  cloud.is_dense = std::all_of(cloud.begin(), cloud.end(), [](const pcl::PointXYZ& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  });
}

// --- the three data formats --------------------------------------------------------------

// Every point a complete line of numbers of the declared types (blank lines are skipped;
// lines after the last point are ignored).
pcl::PointCloud<pcl::PointXYZ> readAscii(const std::string& path, std::istream& in,
                                         const PcdHeader& h) {
  std::vector<std::size_t> field_of;  // value index -> field
  for (std::size_t i = 0; i < h.fields.size(); ++i)
    field_of.insert(field_of.end(), static_cast<std::size_t>(h.counts[i]), i);
  pcl::PointCloud<pcl::PointXYZ> cloud = emptyCloudOf(h);
  long complete = 0;
  std::string line, tok;
  while (complete < h.points && std::getline(in, line)) {
    std::istringstream ls(line);
    std::size_t n = 0;
    float xyz[3] = {0, 0, 0};
    while (ls >> tok) {
      if (n < field_of.size()) {
        const std::size_t f = field_of[n];
        if (!isAsciiValue(tok, h.types[f], h.sizes[f]))
          corrupt(path, "point " + std::to_string(complete + 1) + ": '" + tok.substr(0, 32) +
                            "' is not a " + (h.types[f] == 'F' ? "number" : "integer") +
                            " (field '" + h.fields[f] + "')");
        for (int k = 0; k < 3; ++k)
          if (f == h.xyz[k]) xyz[k] = asciiValue(tok, h.types[f]);
      }
      ++n;
    }
    if (n == 0) continue;
    if (n != field_of.size())
      corrupt(path, "point " + std::to_string(complete + 1) + " has " + std::to_string(n) +
                        " values, expected " + std::to_string(field_of.size()));
    cloud[static_cast<std::size_t>(complete)] = pcl::PointXYZ(xyz[0], xyz[1], xyz[2]);
    ++complete;
  }
  if (complete < h.points)
    corrupt(path, "truncated: " + std::to_string(complete) + " of " + std::to_string(h.points) +
                      " points");
  return cloud;
}

// Points one after the other, point_step bytes each; read a block of points at a time.
pcl::PointCloud<pcl::PointXYZ> readBinary(const std::string& path, std::istream& in,
                                          const PcdHeader& h) {
  pcl::PointCloud<pcl::PointXYZ> cloud = emptyCloudOf(h);
  const std::size_t step = static_cast<std::size_t>(h.point_step);
  const std::size_t block = std::max<std::size_t>(1, (1 << 20) / step);
  std::vector<std::uint8_t> buf(block * step);
  const auto points = static_cast<std::size_t>(h.points);
  for (std::size_t first = 0; first < points; first += block) {
    const std::size_t n = std::min(block, points - first);
    if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(n * step)))
      corrupt(path, "truncated binary data");
    for (std::size_t i = 0; i < n; ++i) {
      float v[3];
      for (int k = 0; k < 3; ++k) {
        const std::size_t f = h.xyz[k];
        v[k] = binaryValue(buf.data() + i * step + h.offsets[f], h.types[f], h.sizes[f]);
      }
      cloud[first + i] = pcl::PointXYZ(v[0], v[1], v[2]);
    }
  }
  return cloud;
}

// LZF-compressed, the fields one after the other (all x, then all y, ...): only the bytes of
// the x, y and z fields are kept.
pcl::PointCloud<pcl::PointXYZ> readCompressed(const std::string& path, std::istream& in,
                                              const PcdHeader& h, std::uint64_t available) {
  pcl::PointCloud<pcl::PointXYZ> cloud = emptyCloudOf(h);
  if (h.points == 0) return cloud;
  std::uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
  if (!in.read(reinterpret_cast<char*>(sizes), sizeof(sizes)))
    corrupt(path, "truncated compressed data");
  const auto points = static_cast<std::uint64_t>(h.points);
  if (sizes[1] != h.point_step * points)
    corrupt(path, "compressed block size does not match the header");
  if (available < sizeof(sizes) + static_cast<std::uint64_t>(sizes[0]))
    corrupt(path, "truncated: compressed block is " + std::to_string(sizes[0]) +
                      " bytes, file holds " + std::to_string(available - sizeof(sizes)));
  std::uint64_t start[3];
  std::vector<std::uint8_t> bytes[3];
  for (int k = 0; k < 3; ++k) {
    const std::size_t f = h.xyz[k];
    start[k] = h.offsets[f] * points;  // field-major: a field's block starts here
    bytes[k].resize(static_cast<std::size_t>(points) * static_cast<std::size_t>(h.sizes[f]));
  }
  const std::string err = lzfDecompress(
      in, sizes[0], sizes[1], [&](std::uint64_t pos, const std::uint8_t* data, std::size_t n) {
        for (int k = 0; k < 3; ++k) {
          const std::uint64_t lo = std::max(pos, start[k]);
          const std::uint64_t hi = std::min<std::uint64_t>(pos + n, start[k] + bytes[k].size());
          if (lo < hi) std::memcpy(bytes[k].data() + (lo - start[k]), data + (lo - pos), hi - lo);
        }
      });
  if (!err.empty()) corrupt(path, "bad compressed data (" + err + ")");
  for (std::size_t i = 0; i < points; ++i) {
    float v[3];
    for (int k = 0; k < 3; ++k) {
      const std::size_t f = h.xyz[k];
      v[k] = binaryValue(bytes[k].data() + i * h.sizes[f], h.types[f], h.sizes[f]);
    }
    cloud[i] = pcl::PointXYZ(v[0], v[1], v[2]);
  }
  return cloud;
}

// The output of lzfDecompress: a buffer that keeps the last kWindow bytes for back references
// and hands the rest to the sink whenever it is full.
class LzfOutput {
 public:
  static constexpr std::size_t kWindow = 8192;  // the longest LZF back reference
  explicit LzfOutput(const ByteSink& sink) : sink_(sink), buf_(kWindow + (1 << 16)) {}

  std::uint64_t position() const { return base_ + n_; }

  void put(std::uint8_t b) {
    if (n_ == buf_.size()) shift();
    buf_[n_++] = b;
  }

  // Copies `len` bytes from `distance` bytes back (overlap allowed: byte by byte).
  void copyBack(std::uint64_t distance, std::size_t len) {
    for (std::size_t i = 0; i < len; ++i) {
      if (n_ == buf_.size()) shift();
      buf_[n_] = buf_[n_ - distance];
      ++n_;
    }
  }

  void flush() {
    if (n_ > emitted_) sink_(base_ + emitted_, buf_.data() + emitted_, n_ - emitted_);
    emitted_ = n_;
  }

 private:
  void shift() {
    flush();
    std::memmove(buf_.data(), buf_.data() + n_ - kWindow, kWindow);
    base_ += n_ - kWindow;
    n_ = emitted_ = kWindow;
  }

  const ByteSink& sink_;
  std::vector<std::uint8_t> buf_;
  std::uint64_t base_ = 0;  // output position of buf_[0]
  std::size_t n_ = 0, emitted_ = 0;
};

// A stream's next `remaining` bytes, read in blocks.
class ByteSource {
 public:
  ByteSource(std::istream& in, std::uint64_t remaining) : in_(in), remaining_(remaining) {}
  bool next(std::uint8_t& b) {
    if (pos_ == len_) {
      const std::uint64_t want = std::min<std::uint64_t>(remaining_, buf_.size());
      if (want == 0 ||
          !in_.read(reinterpret_cast<char*>(buf_.data()), static_cast<std::streamsize>(want)))
        return false;
      remaining_ -= want;
      len_ = static_cast<std::size_t>(want);
      pos_ = 0;
    }
    b = buf_[pos_++];
    return true;
  }
  bool done() const { return pos_ == len_ && remaining_ == 0; }

 private:
  std::istream& in_;
  std::uint64_t remaining_;
  std::vector<std::uint8_t> buf_ = std::vector<std::uint8_t>(1 << 16);
  std::size_t pos_ = 0, len_ = 0;
};

}  // namespace

std::string lzfDecompress(std::istream& in, std::uint64_t compressed, std::uint64_t size,
                          const ByteSink& sink) {
  ByteSource src(in, compressed);
  LzfOutput out(sink);
  std::uint8_t ctrl = 0, b = 0;
  while (!src.done()) {
    if (!src.next(ctrl)) return "truncated stream";
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      if (out.position() + ctrl + 1 > size) return "more data than declared";
      for (int i = 0; i <= ctrl; ++i) {
        if (!src.next(b)) return "truncated literal";
        out.put(b);
      }
      continue;
    }
    std::size_t len = ctrl >> 5;  // a back reference of len + 2 bytes
    if (len == 7) {
      if (!src.next(b)) return "truncated back reference";
      len += b;
    }
    if (!src.next(b)) return "truncated back reference";
    const std::uint64_t distance = ((static_cast<std::uint64_t>(ctrl & 0x1f) << 8) | b) + 1;
    if (distance > out.position()) return "back reference before the start";
    if (out.position() + len + 2 > size) return "more data than declared";
    out.copyBack(distance, len + 2);
  }
  out.flush();
  if (out.position() != size)
    return std::to_string(out.position()) + " bytes, the header declares " + std::to_string(size);
  return "";
}

pcl::PointCloud<pcl::PointXYZ> read(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw CloudReadError(CloudReadError::Code::kCannotOpen, path + ": no such file");
  if (!fs::is_regular_file(path, ec))
    throw CloudReadError(CloudReadError::Code::kCannotOpen, path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw CloudReadError(CloudReadError::Code::kCannotOpen, path + ": cannot open for reading");
  const auto file_size = static_cast<std::uint64_t>(fs::file_size(path, ec));
  PcdHeader h = readHeader(path, in);
  checkHeader(path, h);
  const auto data_start = static_cast<std::uint64_t>(in.tellg());
  const std::uint64_t available = file_size > data_start ? file_size - data_start : 0;
  const std::uint64_t needed = h.point_step * static_cast<std::uint64_t>(h.points);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (h.data == "ascii") {
    cloud = readAscii(path, in, h);
  } else if (h.data == "binary") {
    if (available < needed)
      corrupt(path, "truncated: " + std::to_string(available) + " data bytes, expected " +
                        std::to_string(needed));
    cloud = readBinary(path, in, h);
  } else {
    cloud = readCompressed(path, in, h, available);
  }
  markDensity(cloud);
  return cloud;
}

}  // namespace pcd
}  // namespace haf_grasp
