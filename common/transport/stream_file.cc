#include "common/transport/stream_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>

namespace copo::transport {
namespace {

// A length beyond this is corruption, not a message (the transport's own frame limit).
constexpr uint64_t kMaxRecordBytes = uint64_t{256} << 20;

std::string Errno() { return std::strerror(errno); }

void PutVarint(uint64_t v, std::string* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

}  // namespace

// ---------------------------------------------------------------------------------------
// StreamWriter

namespace {

std::string Header() {
  std::string h(kStreamMagic, 8);
  const uint32_t version = proto::Schema::CURRENT;
  for (int i = 0; i < 4; ++i) h.push_back(static_cast<char>(version >> (8 * i)));
  return h;
}

bool PwriteAll(int fd, const char* data, std::size_t n, uint64_t at) {
  while (n > 0) {
    const ssize_t w = ::pwrite(fd, data, n, static_cast<off_t>(at));
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
    at += static_cast<uint64_t>(w);
  }
  return true;
}

// Up to n bytes at offset at (fewer only at the end of the file); -1 on an error.
ssize_t PreadAll(int fd, void* data, std::size_t n, uint64_t at) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r =
        ::pread(fd, static_cast<char*>(data) + got, n - got, static_cast<off_t>(at + got));
    if (r < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  return static_cast<ssize_t>(got);
}

}  // namespace

StatusOr<std::unique_ptr<StreamWriter>> StreamWriter::Open(const std::string& path, bool fresh) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Status::IoError("cannot create stream file " + path + ": " + Errno());
  std::unique_ptr<StreamWriter> w(new StreamWriter(fd, path));  // closes fd on every return
  auto io_error = [&](const char* what) {
    return Status::IoError(std::string(what) + " stream file " + path + ": " + Errno());
  };
  // Two writers appending to one file would interleave their records.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK)
      return Status::Busy("stream file " + path + " is being written by another process");
    return io_error("cannot lock");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) return io_error("cannot read");
  if (!S_ISREG(st.st_mode))
    return Status::Invalid("stream file " + path + " is not a regular file");
  uint64_t size = static_cast<uint64_t>(st.st_size);
  const std::string header = Header();
  std::string head(std::min<uint64_t>(size, kStreamHeaderBytes), '\0');
  if (PreadAll(fd, head.data(), head.size(), 0) != static_cast<ssize_t>(head.size()))
    return io_error("cannot read");
  if (head.compare(0, std::min<std::size_t>(head.size(), 8), header, 0,
                   std::min<std::size_t>(head.size(), 8)) != 0)
    return Status::Invalid(path + " is not a copo stream file (no COPOSTR1 header); not " +
                           "appending to it");
  // A stream (of any version) is emptied only once its lock is ours: a second trial
  // recording to the file is refused above, before it could take the first one's record.
  if (fresh && size > 0) {
    if (::ftruncate(fd, 0) != 0) return io_error("cannot truncate");
    size = 0;
    head.clear();
  }
  if (size < kStreamHeaderBytes) {
    // New, or a header torn by a kill: start the file over.
    if (header.compare(0, head.size(), head) != 0)
      return Status::Invalid(path + " is not a copo stream file (a damaged header); not " +
                             "appending to it");
    if (::ftruncate(fd, 0) != 0 || !PwriteAll(fd, header.data(), header.size(), 0))
      return io_error("cannot write");
    w->size_ = kStreamHeaderBytes;
    w->truncated_bytes_ = static_cast<int64_t>(size);
    return w;
  }
  if (head != header) {
    uint32_t version = 0;
    for (int i = 0; i < 4; ++i)
      version |= uint32_t{static_cast<unsigned char>(head[8 + i])} << (8 * i);
    return Status::Invalid(path + " was recorded with schema version " + std::to_string(version) +
                           "; this build records version " +
                           std::to_string(proto::Schema::CURRENT) + ": not appending to it");
  }
  // Walk the record framing to the end of the last whole record.
  uint64_t at = kStreamHeaderBytes;
  while (at < size) {
    unsigned char v[5];
    const ssize_t got = PreadAll(fd, v, sizeof v, at);
    if (got < 0) return io_error("cannot read");
    uint64_t length = 0;
    int n = 0;
    bool whole = false;
    while (n < got) {
      length |= uint64_t(v[n] & 0x7f) << (7 * n);
      if ((v[n++] & 0x80) == 0) {
        whole = true;
        break;
      }
    }
    if (!whole && got == static_cast<ssize_t>(sizeof v))
      return Status::Corrupt("stream file " + path + " is corrupt: record length at byte offset " +
                             std::to_string(at) + " is longer than 5 bytes; not appending to it");
    if (whole && length > kMaxRecordBytes)
      return Status::Corrupt("stream file " + path + " is corrupt: record length " +
                             std::to_string(length) + " at byte offset " + std::to_string(at) +
                             "; not appending to it");
    if (!whole || length > size - at - n) break;  // torn: it runs past the end of the file
    at += n + length;
    ++w->records_at_open_;
  }
  if (at < size) {
    if (::ftruncate(fd, static_cast<off_t>(at)) != 0) return io_error("cannot truncate");
    w->truncated_bytes_ = static_cast<int64_t>(size - at);
  }
  w->size_ = at;
  return w;
}

StreamWriter::~StreamWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status StreamWriter::Write(const proto::Envelope& envelope) {
  if (fd_ < 0) return Status::Invalid("stream file " + path_ + " is closed");
  if (broken_)
    return Status::IoError("stream file " + path_ +
                           " ends in a partial record after a failed write; not writing more");
  // The version goes in front as its own field (protobuf takes fields in any order), so
  // the caller's Envelope is neither copied nor changed.
  std::string prefix;
  if (!envelope.has_schema_version()) {
    prefix.push_back(0x08);  // field 1, varint
    PutVarint(proto::Schema::CURRENT, &prefix);
  }
  const std::size_t body = envelope.ByteSizeLong();
  const uint64_t length = prefix.size() + body;
  if (length > kMaxRecordBytes) {
    return Status::Invalid("Envelope of " + std::to_string(length) + " bytes is too large for " +
                           path_);
  }
  std::string record;
  record.reserve(5 + length);
  PutVarint(length, &record);
  record += prefix;
  const std::size_t at = record.size();
  record.resize(at + body);
  if (!envelope.SerializeToArray(record.data() + at, static_cast<int>(body))) {
    return Status::Invalid("Envelope does not serialise");
  }
  // One system call per record, no user-space buffer: a killed process loses at most the
  // record being written, which the next Open cuts off.
  if (!PwriteAll(fd_, record.data(), record.size(), size_)) {
    const std::string err = Errno();
    if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) broken_ = true;
    return Status::IoError("cannot write stream file " + path_ + ": " + err);
  }
  size_ += record.size();
  return Status::Ok();
}

Status StreamWriter::Sync() {
  if (fd_ < 0) return Status::Invalid("stream file " + path_ + " is closed");
  if (::fsync(fd_) != 0)
    return Status::IoError("cannot sync stream file " + path_ + ": " + Errno());
  return Status::Ok();
}

Status StreamWriter::Close() {
  if (fd_ < 0) return Status::Ok();
  Status s = Sync();
  if (::close(fd_) != 0 && s.ok())
    s = Status::IoError("cannot finish stream file " + path_ + ": " + Errno());
  fd_ = -1;
  return s;
}

// ---------------------------------------------------------------------------------------
// StreamReader

StatusOr<std::unique_ptr<StreamReader>> StreamReader::Open(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    if (errno == ENOENT) return Status::NotFound("stream file " + path + " does not exist");
    return Status::IoError("cannot open stream file " + path + ": " + Errno());
  }
  std::unique_ptr<StreamReader> reader(new StreamReader(f, path));
  struct stat st {};
  if (::fstat(fileno(f), &st) == 0) reader->size_ = static_cast<uint64_t>(st.st_size);
  unsigned char header[kStreamHeaderBytes];
  const std::size_t got = std::fread(header, 1, sizeof header, f);
  if (got < 8 || std::memcmp(header, kStreamMagic, 8) != 0) {
    return Status::Invalid(path + " is not a copo stream file (no COPOSTR1 header)");
  }
  if (got < sizeof header) {
    return Status::Corrupt(path + ": truncated stream header at byte offset " +
                           std::to_string(got));
  }
  uint32_t version = 0;
  for (int i = 0; i < 4; ++i) version |= uint32_t{header[8 + i]} << (8 * i);
  if (version != proto::Schema::CURRENT) {
    return Status::Invalid(path + " was recorded with schema version " + std::to_string(version) +
                           "; this build reads version " + std::to_string(proto::Schema::CURRENT));
  }
  return reader;
}

StreamReader::~StreamReader() {
  if (file_ != nullptr) std::fclose(file_);
}

StatusOr<bool> StreamReader::Next(proto::Envelope* out) {
  const uint64_t start = offset_;
  // Damage, not a wrong argument (common/status.h: exit 8).
  auto at = [&](const std::string& what) {
    return Status::Corrupt(path_ + ": " + what + " at byte offset " + std::to_string(start));
  };
  uint64_t length = 0;
  int shift = 0;
  for (int i = 0;; ++i) {
    const int c = std::fgetc(file_);
    if (c == EOF) {
      if (std::ferror(file_)) return Status::IoError("cannot read " + path_ + ": " + Errno());
      if (i == 0) return false;  // clean end: on a record boundary
      return at("truncated record length");
    }
    ++offset_;
    length |= uint64_t(c & 0x7f) << shift;
    if ((c & 0x80) == 0) break;
    shift += 7;
    if (i == 4) return at("corrupt record length (varint longer than 5 bytes)");
  }
  if (length > kMaxRecordBytes) {
    return at("corrupt record length " + std::to_string(length));
  }
  // A length that runs past the end of the file is a truncation; reading only what is
  // there keeps a corrupt length from allocating much.
  const uint64_t left = size_ > offset_ ? size_ - offset_ : 0;
  const uint64_t wanted = size_ == 0 ? length : std::min(length, left);
  buffer_.resize(wanted);
  const std::size_t got = wanted == 0 ? 0 : std::fread(buffer_.data(), 1, wanted, file_);
  offset_ += got;
  if (got != length) {
    if (std::ferror(file_)) return Status::IoError("cannot read " + path_ + ": " + Errno());
    return at("truncated record (" + std::to_string(got) + " of " + std::to_string(length) +
              " bytes)");
  }
  out->Clear();
  if (!out->ParseFromArray(buffer_.data(), static_cast<int>(length))) {
    out->Clear();
    return at("corrupt record (not an Envelope)");
  }
  return true;
}

}  // namespace copo::transport
