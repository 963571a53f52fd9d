#include "common/transport/stream_file.h"

#include <sys/stat.h>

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

StatusOr<std::unique_ptr<StreamWriter>> StreamWriter::Open(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return Status::IoError("cannot create stream file " + path + ": " + Errno());
  unsigned char header[kStreamHeaderBytes];
  std::memcpy(header, kStreamMagic, 8);
  const uint32_t version = proto::Schema::CURRENT;
  for (int i = 0; i < 4; ++i) header[8 + i] = static_cast<unsigned char>(version >> (8 * i));
  if (std::fwrite(header, 1, sizeof header, f) != sizeof header) {
    const std::string err = Errno();
    std::fclose(f);
    return Status::IoError("cannot write stream file " + path + ": " + err);
  }
  return std::unique_ptr<StreamWriter>(new StreamWriter(f, path));
}

StreamWriter::~StreamWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

Status StreamWriter::Write(const proto::Envelope& envelope) {
  if (file_ == nullptr) return Status::Invalid("stream file " + path_ + " is closed");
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
  if (std::fwrite(record.data(), 1, record.size(), file_) != record.size()) {
    return Status::IoError("cannot write stream file " + path_ + ": " + Errno());
  }
  return Status::Ok();
}

Status StreamWriter::Close() {
  if (file_ == nullptr) return Status::Ok();
  const bool failed = std::ferror(file_) != 0;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (failed || rc != 0) return Status::IoError("cannot finish stream file " + path_);
  return Status::Ok();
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
    return Status::Invalid(path + ": truncated stream header at byte offset " +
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
  auto at = [&](const std::string& what) {
    return Status::Invalid(path_ + ": " + what + " at byte offset " + std::to_string(start));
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
