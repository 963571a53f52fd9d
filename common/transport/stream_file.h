// Recorded message streams (copo replay, tests/data/): Envelopes written to a file in the
// order they were sent, read back one at a time.
//
// Format: a 12-byte header, the magic "COPOSTR1" then the schema version as a 32-bit
// little-endian integer; then records, each a base-128 varint length (at most 5 bytes)
// followed by that many bytes of one serialised Envelope. A file ends cleanly only on a
// record boundary: the reader reports a torn last record as an error naming its offset,
// and a writer appending to the file cuts it off. docs/stream_format.md has the details.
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
  // Creates path with the header, or appends to it when it is already a stream of this
  // schema version, so that a restarted learner keeps what it recorded. A torn last record
  // (the writer was killed mid-write) is cut off first; a foreign file, one of another
  // schema version, or one that is damaged before its end is refused, naming it. One
  // writer at a time: a file another process is writing is Busy. `fresh`: start the file
  // over (a new trial's record), once its lock is held.
  static StatusOr<std::unique_ptr<StreamWriter>> Open(const std::string& path, bool fresh = false);
  ~StreamWriter();  // closes if Close was not called; errors then go unreported
  StreamWriter(const StreamWriter&) = delete;
  StreamWriter& operator=(const StreamWriter&) = delete;

  // Appends one record; schema_version is set to Schema::CURRENT when unset. The record
  // is in the kernel when this returns (it survives the process being killed, not a power
  // cut: see Sync). A failed write takes its partial record back off the file.
  Status Write(const proto::Envelope& envelope);
  // fsync: what was written survives a crash of the machine.
  Status Sync();
  // Syncs and closes.
  Status Close();

  // What Open found: the whole records already there, and the bytes of a torn last record
  // it cut off (0 when the file ended cleanly), for a log line.
  int64_t records_at_open() const { return records_at_open_; }
  int64_t truncated_bytes() const { return truncated_bytes_; }

 private:
  StreamWriter(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_;
  std::string path_;
  uint64_t size_ = 0;    // the file's length: the end of the last whole record
  bool broken_ = false;  // a failed write could not be taken back; no more records
  int64_t records_at_open_ = 0, truncated_bytes_ = 0;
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
