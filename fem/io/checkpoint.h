// Checkpoints of long runs (`cosim run`, `cosim trial run`): a small binary
// file of named records (double arrays, integer arrays, strings) that holds
// everything a run needs to continue where it stopped, bitwise as if it had
// never been interrupted.
//
// File layout (little-endian, as written by x86-64 / aarch64):
//   "COSIM-CHECKPOINT"                       16-byte magic
//   u32 version (kCheckpointVersion)
//   u32 number of records
//   per record: u32 name length, name, u8 type (1 doubles, 2 int64, 3 string),
//               u64 count (elements; bytes for strings), the data
//   u32 CRC-32 (zlib) of every byte before it
// Writing is atomic: the file goes to "<path>.tmp", is flushed to disk
// (fsync), then renamed over <path> and the folder synced, so a kill at any
// moment leaves either the previous checkpoint or the new one, never a torn
// file. Reading checks the magic, the version, every declared size against the
// bytes left in the file and the CRC, and throws std::runtime_error naming the
// file and the byte offset of the first problem.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/model.h"

namespace cosim::fem::io {

inline constexpr std::uint32_t kCheckpointVersion = 1;

class Checkpoint {
 public:
  void SetDoubles(const std::string& key, std::vector<double> v);
  void SetVector(const std::string& key, const Eigen::VectorXd& v);
  void SetInts(const std::string& key, std::vector<std::int64_t> v);
  void SetInt(const std::string& key, std::int64_t v) { SetInts(key, {v}); }
  void SetDouble(const std::string& key, double v) { SetDoubles(key, {v}); }
  void SetString(const std::string& key, std::string v);

  bool Has(const std::string& key) const;
  // The record `key`; throws std::runtime_error naming the checkpoint file
  // (the one read, or "checkpoint") and the key if missing or of another type.
  const std::vector<double>& Doubles(const std::string& key) const;
  Eigen::VectorXd Vector(const std::string& key) const;
  const std::vector<std::int64_t>& Ints(const std::string& key) const;
  std::int64_t Int(const std::string& key) const;    // a one-element int record
  double Double(const std::string& key) const;       // a one-element double record
  const std::string& String(const std::string& key) const;

  // The whole file as bytes (layout above) and the atomic write.
  std::string Serialize() const;
  void WriteAtomic(const std::string& path) const;
  static Checkpoint Parse(const std::string& bytes, const std::string& source);
  static Checkpoint Read(const std::string& path);

  const std::string& source() const { return source_; }

 private:
  [[noreturn]] void Missing(const std::string& key, const char* type) const;
  std::map<std::string, std::vector<double>> doubles_;
  std::map<std::string, std::vector<std::int64_t>> ints_;
  std::map<std::string, std::string> strings_;
  std::string source_ = "checkpoint";
};

// fem::State under a key prefix ("<prefix>.time", ".u", ...). LoadState
// checks the vector sizes against the model (3 per node) and throws naming
// the file and the key.
void SaveState(const State& s, const std::string& prefix, Checkpoint* c);
State LoadState(const Checkpoint& c, const std::string& prefix, const Model& model);

// A fingerprint of input files (FNV-1a 64 of their bytes, in hex), to refuse
// resuming a run whose inputs changed. Throws naming a file that cannot be read.
std::string FingerprintFiles(const std::vector<std::string>& paths);

// Truncates the file at `path` to `size` bytes (outputs appended after the
// checkpoint are dropped on resume). Throws naming the file if it is shorter
// than `size` (the outputs do not belong to this checkpoint) or cannot be
// truncated.
void TruncateFile(const std::string& path, std::uint64_t size);
// The size of a file in bytes; throws naming the file if it does not exist.
std::uint64_t FileSize(const std::string& path);

// Outputs that grow row by row (CSV, logfiles), all in folder `dir`: their
// names and sizes at the checkpoint under `key`, and on resume cutting each
// back to its size (the rows written after the checkpoint are written again).
void SaveFileSizes(const std::string& key, const std::string& dir, const std::vector<std::string>& names,
                   Checkpoint* c);
void TruncateToCheckpoint(const Checkpoint& c, const std::string& key, const std::string& dir);

// Fault injection for the kill-and-resume tests: with the environment
// variable COSIM_KILL_AT="<point>:<n>", the n-th time this process reaches
// KillPoint(<point>) it sends itself SIGKILL (no buffers flushed, no
// destructors: what `kill -9` does). Points: "checkpoint_tmp" (the new
// checkpoint written, not yet renamed into place), "checkpoint" (after the
// rename), "step" (after a step's outputs, between checkpoints). Without the
// variable: nothing.
void KillPoint(const char* point);

}  // namespace cosim::fem::io
