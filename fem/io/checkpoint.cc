#include "fem/io/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <csignal>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace cosim::fem::io {
namespace {

constexpr char kMagic[] = "COSIM-CHECKPOINT";  // 16 bytes (no NUL written)
constexpr std::size_t kMagicSize = 16;
enum : std::uint8_t { kDoubles = 1, kInts = 2, kString = 3 };

template <class T>
void Put(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof v);
}

class Cursor {
 public:
  Cursor(const std::string& bytes, const std::string& source) : b_(bytes), src_(source) {}
  [[noreturn]] void Fail(const std::string& why) const {
    throw std::runtime_error(src_ + ": checkpoint " + why + " (byte offset " + std::to_string(pos_) + ")");
  }
  std::size_t Left() const { return b_.size() - pos_; }
  template <class T>
  T Get(const char* what) {
    if (Left() < sizeof(T)) Fail(std::string("ends inside ") + what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string Bytes(std::uint64_t n, const char* what) {
    if (n > Left()) Fail(std::string(what) + " of " + std::to_string(n) + " bytes extends past the end of the file");
    std::string s = b_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& b_;
  const std::string& src_;
  std::size_t pos_ = 0;
};

std::uint32_t Crc(const char* data, std::size_t n) {
  uLong c = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    c = crc32(c, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(c);
}

}  // namespace

void Checkpoint::SetDoubles(const std::string& key, std::vector<double> v) { doubles_[key] = std::move(v); }
void Checkpoint::SetVector(const std::string& key, const Eigen::VectorXd& v) {
  doubles_[key] = std::vector<double>(v.data(), v.data() + v.size());
}
void Checkpoint::SetInts(const std::string& key, std::vector<std::int64_t> v) { ints_[key] = std::move(v); }
void Checkpoint::SetString(const std::string& key, std::string v) { strings_[key] = std::move(v); }

bool Checkpoint::Has(const std::string& key) const {
  return doubles_.count(key) || ints_.count(key) || strings_.count(key);
}

void Checkpoint::Missing(const std::string& key, const char* type) const {
  throw std::runtime_error(source_ + ": the checkpoint has no " + type + " record '" + key +
                           "' (written by another version of cosim, or for another kind of run)");
}

const std::vector<double>& Checkpoint::Doubles(const std::string& key) const {
  const auto it = doubles_.find(key);
  if (it == doubles_.end()) Missing(key, "number");
  return it->second;
}
Eigen::VectorXd Checkpoint::Vector(const std::string& key) const {
  const std::vector<double>& d = Doubles(key);
  return Eigen::Map<const Eigen::VectorXd>(d.data(), static_cast<Eigen::Index>(d.size()));
}
const std::vector<std::int64_t>& Checkpoint::Ints(const std::string& key) const {
  const auto it = ints_.find(key);
  if (it == ints_.end()) Missing(key, "integer");
  return it->second;
}
std::int64_t Checkpoint::Int(const std::string& key) const {
  const std::vector<std::int64_t>& v = Ints(key);
  if (v.size() != 1)
    throw std::runtime_error(source_ + ": checkpoint record '" + key + "' holds " + std::to_string(v.size()) +
                             " integers, one expected");
  return v[0];
}
double Checkpoint::Double(const std::string& key) const {
  const std::vector<double>& v = Doubles(key);
  if (v.size() != 1)
    throw std::runtime_error(source_ + ": checkpoint record '" + key + "' holds " + std::to_string(v.size()) +
                             " numbers, one expected");
  return v[0];
}
const std::string& Checkpoint::String(const std::string& key) const {
  const auto it = strings_.find(key);
  if (it == strings_.end()) Missing(key, "text");
  return it->second;
}

std::string Checkpoint::Serialize() const {
  std::string out(kMagic, kMagicSize);
  Put(&out, kCheckpointVersion);
  Put(&out, static_cast<std::uint32_t>(doubles_.size() + ints_.size() + strings_.size()));
  auto head = [&](const std::string& name, std::uint8_t type, std::uint64_t count) {
    Put(&out, static_cast<std::uint32_t>(name.size()));
    out += name;
    Put(&out, type);
    Put(&out, count);
  };
  for (const auto& [k, v] : doubles_) {
    head(k, kDoubles, v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  for (const auto& [k, v] : ints_) {
    head(k, kInts, v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(std::int64_t));
  }
  for (const auto& [k, v] : strings_) {
    head(k, kString, v.size());
    out += v;
  }
  Put(&out, Crc(out.data(), out.size()));
  return out;
}

Checkpoint Checkpoint::Parse(const std::string& bytes, const std::string& source) {
  Checkpoint c;
  c.source_ = source;
  Cursor cur(bytes, source);
  if (bytes.size() < kMagicSize || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0)
    cur.Fail("magic missing: not a cosim checkpoint");
  cur.Bytes(kMagicSize, "magic");
  const auto version = cur.Get<std::uint32_t>("the version");
  if (version != kCheckpointVersion)
    cur.Fail("version " + std::to_string(version) + " is not this cosim's (" + std::to_string(kCheckpointVersion) +
             ")");
  // The CRC first: a damaged file is reported as damaged, not by whichever field it hit.
  if (bytes.size() < kMagicSize + 12) cur.Fail("is truncated");
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  if (Crc(bytes.data(), bytes.size() - 4) != stored) cur.Fail("CRC mismatch: the file is damaged or truncated");
  const auto n = cur.Get<std::uint32_t>("the record count");
  for (std::uint32_t r = 0; r < n; ++r) {
    const auto len = cur.Get<std::uint32_t>("a record name length");
    const std::string name = cur.Bytes(len, "a record name");
    const auto type = cur.Get<std::uint8_t>("a record type");
    const auto count = cur.Get<std::uint64_t>("a record size");
    if (c.Has(name)) cur.Fail("record '" + name + "' appears twice");
    switch (type) {
      case kDoubles: {
        if (count > cur.Left() / sizeof(double)) cur.Fail("record '" + name + "' extends past the end of the file");
        std::vector<double> v(static_cast<std::size_t>(count));
        const std::string raw = cur.Bytes(count * sizeof(double), "a record");
        if (!v.empty()) std::memcpy(v.data(), raw.data(), v.size() * sizeof(double));
        c.doubles_[name] = std::move(v);
        break;
      }
      case kInts: {
        if (count > cur.Left() / sizeof(std::int64_t))
          cur.Fail("record '" + name + "' extends past the end of the file");
        std::vector<std::int64_t> v(static_cast<std::size_t>(count));
        const std::string raw = cur.Bytes(count * sizeof(std::int64_t), "a record");
        if (!v.empty()) std::memcpy(v.data(), raw.data(), v.size() * sizeof(std::int64_t));
        c.ints_[name] = std::move(v);
        break;
      }
      case kString:
        c.strings_[name] = cur.Bytes(count, "a text record");
        break;
      default:
        cur.Fail("record '" + name + "' has unknown type " + std::to_string(type));
    }
  }
  if (cur.Left() != 4) cur.Fail(std::to_string(cur.Left() - 4) + " bytes follow the last record");
  return c;
}

Checkpoint Checkpoint::Read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open the checkpoint");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw std::runtime_error(path + ": cannot read the checkpoint");
  return Parse(bytes, path);
}

void Checkpoint::WriteAtomic(const std::string& path) const {
  const std::string bytes = Serialize();
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what, int err, int fd) {
    if (fd >= 0) ::close(fd);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": checkpoint " + what + ": " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot open for writing", errno, -1);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail("write failed", k < 0 ? errno : EIO, fd);
    done += static_cast<std::size_t>(k);
  }
  if (::fsync(fd) != 0) fail("write failed (fsync)", errno, fd);
  if (::close(fd) != 0) fail("write failed (close)", errno, -1);
  KillPoint("checkpoint_tmp");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename the temporary file into place", errno, -1);
  // The rename itself reaches the disk with the folder.
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  KillPoint("checkpoint");
}

void KillPoint(const char* point) {
  static const char* spec = std::getenv("COSIM_KILL_AT");
  if (!spec) return;
  static std::map<std::string, int> reached;
  const std::string s(spec);
  const size_t colon = s.rfind(':');
  if (colon == std::string::npos || s.compare(0, colon, point) != 0) return;
  const int n = std::atoi(s.c_str() + colon + 1);
  if (++reached[point] == n) std::raise(SIGKILL);
}

void SaveState(const State& s, const std::string& prefix, Checkpoint* c) {
  c->SetDouble(prefix + ".time", s.time);
  c->SetDouble(prefix + ".dt_prev", s.dt_prev);
  c->SetVector(prefix + ".u", s.u);
  c->SetVector(prefix + ".v", s.v);
  c->SetVector(prefix + ".a", s.a);
  c->SetVector(prefix + ".u_prev", s.u_prev);
  c->SetDouble(prefix + ".dt_prev2", s.dt_prev2);
  c->SetVector(prefix + ".u_prev2", s.u_prev2);
  c->SetDoubles(prefix + ".region_activation", s.region_activation);
}

State LoadState(const Checkpoint& c, const std::string& prefix, const Model& model) {
  State s;
  s.time = c.Double(prefix + ".time");
  s.dt_prev = c.Double(prefix + ".dt_prev");
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(model.mesh.NumNodes());
  auto vec = [&](const std::string& k, bool may_be_empty) {
    Eigen::VectorXd v = c.Vector(prefix + k);
    if (v.size() != n && !(may_be_empty && v.size() == 0))
      throw std::runtime_error(c.source() + ": checkpoint record '" + prefix + k + "' has " +
                               std::to_string(v.size()) + " values, the model has " + std::to_string(n) +
                               " dofs (another model?)");
    if (!v.allFinite())
      throw std::runtime_error(c.source() + ": checkpoint record '" + prefix + k + "' holds a non-finite value");
    return v;
  };
  s.u = vec(".u", false);
  s.v = vec(".v", true);
  s.a = vec(".a", true);
  s.u_prev = vec(".u_prev", true);
  s.u_prev2 = vec(".u_prev2", true);
  s.dt_prev2 = c.Double(prefix + ".dt_prev2");
  s.region_activation = c.Doubles(prefix + ".region_activation");
  if (!s.region_activation.empty() && s.region_activation.size() != model.mesh.region_names.size())
    throw std::runtime_error(c.source() + ": checkpoint record '" + prefix + ".region_activation' has " +
                             std::to_string(s.region_activation.size()) + " values, the model has " +
                             std::to_string(model.mesh.region_names.size()) + " regions");
  if (!std::isfinite(s.time) || !std::isfinite(s.dt_prev) || !std::isfinite(s.dt_prev2))
    throw std::runtime_error(c.source() + ": checkpoint state time is not finite");
  return s;
}

std::string FingerprintFiles(const std::vector<std::string>& paths) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::string& p : paths) {
    std::ifstream f(p, std::ios::binary);
    if (!f) throw std::runtime_error(p + ": cannot read (input fingerprint of a checkpoint)");
    char buf[1 << 16];
    while (f.read(buf, sizeof buf) || f.gcount() > 0) {
      for (std::streamsize i = 0; i < f.gcount(); ++i) {
        h ^= static_cast<unsigned char>(buf[i]);
        h *= 1099511628211ull;
      }
      if (!f) break;
    }
    h ^= 0xff;  // file separator
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

std::uint64_t FileSize(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": " + ec.message());
  return n;
}

void TruncateFile(const std::string& path, std::uint64_t size) {
  const std::uint64_t now = FileSize(path);
  if (now < size)
    throw std::runtime_error(path + ": has " + std::to_string(now) + " bytes, the checkpoint recorded " +
                             std::to_string(size) + " (the outputs are not the checkpoint's)");
  std::error_code ec;
  std::filesystem::resize_file(path, size, ec);
  if (ec) throw std::runtime_error(path + ": cannot truncate to the checkpoint: " + ec.message());
}

void SaveFileSizes(const std::string& key, const std::string& dir, const std::vector<std::string>& names,
                   Checkpoint* c) {
  std::string joined;
  std::vector<std::int64_t> sizes;
  for (const std::string& n : names) {
    if (n.find('\n') != std::string::npos) throw std::invalid_argument("checkpoint: a file name holds a newline");
    joined += n + "\n";
    sizes.push_back(static_cast<std::int64_t>(FileSize((std::filesystem::path(dir) / n).string())));
  }
  c->SetString(key + ".files", joined);
  c->SetInts(key + ".sizes", sizes);
}

void TruncateToCheckpoint(const Checkpoint& c, const std::string& key, const std::string& dir) {
  const std::string& joined = c.String(key + ".files");
  const std::vector<std::int64_t>& sizes = c.Ints(key + ".sizes");
  std::vector<std::string> names;
  for (size_t a = 0, b; a < joined.size(); a = b + 1) {
    b = joined.find('\n', a);
    if (b == std::string::npos) b = joined.size();
    names.push_back(joined.substr(a, b - a));
  }
  if (names.size() != sizes.size())
    throw std::runtime_error(c.source() + ": checkpoint lists " + std::to_string(names.size()) + " files and " +
                             std::to_string(sizes.size()) + " sizes under '" + key + "'");
  for (size_t i = 0; i < names.size(); ++i) {
    if (sizes[i] < 0 || names[i].empty() || names[i].find('/') != std::string::npos)
      throw std::runtime_error(c.source() + ": checkpoint output entry " + std::to_string(i) + " is malformed");
    TruncateFile((std::filesystem::path(dir) / names[i]).string(), static_cast<std::uint64_t>(sizes[i]));
  }
}

}  // namespace cosim::fem::io
