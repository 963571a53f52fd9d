// Recorded message streams (copo replay, tests/data/): Envelopes written to a file in the
// order they were sent, read back one at a time.
//
// Format: a 12-byte header, the magic "COPOSTR1" then the schema version as a 32-bit
// little-endian integer; then records, each a base-128 varint length (at most 5 bytes)
// followed by that many bytes of one serialised Envelope. A file ends cleanly only on a
// record boundary.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::transport {

inline constexpr char kStreamMagic[] = "COPOSTR1";  // 8 bytes on disk, no terminator
inline constexpr std::size_t kStreamHeaderBytes = 12;

class StreamWriter {
 public:
  // Creates (or truncates) path and writes the header.
  static StatusOr<std::unique_ptr<StreamWriter>> Open(const std::string& path);
  ~StreamWriter();  // closes if Close was not called; errors then go unreported
  StreamWriter(const StreamWriter&) = delete;
  StreamWriter& operator=(const StreamWriter&) = delete;

  // Appends one record; schema_version is set to Schema::CURRENT when unset.
  Status Write(const proto::Envelope& envelope);
  // Flushes and closes; reports any write error that buffering hid.
  Status Close();

 private:
  StreamWriter(std::FILE* file, std::string path) : file_(file), path_(std::move(path)) {}
  std::FILE* file_;
  std::string path_;
};

class StreamReader {
 public:
  // Refuses a missing file, a file without the magic, and one of another schema version.
  static StatusOr<std::unique_ptr<StreamReader>> Open(const std::string& path);
  ~StreamReader();
  StreamReader(const StreamReader&) = delete;
  StreamReader& operator=(const StreamReader&) = delete;

  // true and *out filled; false at the clean end of the file; an error naming the byte
  // offset of a truncated or corrupt record.
  StatusOr<bool> Next(proto::Envelope* out);

  uint64_t offset() const { return offset_; }  // of the next record

 private:
  StreamReader(std::FILE* file, std::string path) : file_(file), path_(std::move(path)) {}
  std::FILE* file_;
  std::string path_;
  uint64_t offset_ = kStreamHeaderBytes;
  uint64_t size_ = 0;  // of the file at Open, so a corrupt length allocates nothing
  std::string buffer_;
};

}  // namespace copo::transport
