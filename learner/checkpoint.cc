#include "learner/checkpoint.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace copo::learner {
namespace {
namespace fs = std::filesystem;

std::string Errno() { return std::strerror(errno); }

uint32_t Crc32(const std::string& bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes a uInt length: feed a large payload in pieces.
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - at, std::size_t{1} << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(n));
    at += n;
  }
  return static_cast<uint32_t>(crc);
}

void PutLe(uint64_t v, int bytes, std::string* out) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>(v >> (8 * i)));
}

uint64_t GetLe(const std::string& s, std::size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= uint64_t{static_cast<unsigned char>(s[at + i])} << (8 * i);
  return v;
}

bool WriteAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// Makes a rename in dir survive a crash. Some file systems cannot fsync a folder (EINVAL);
// there is nothing more to do on those.
Status SyncDir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Status::IoError("cannot open " + dir.string() + ": " + Errno());
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL)
    return Status::IoError("cannot sync " + dir.string() + ": " + std::strerror(err));
  return Status::Ok();
}

// path.tmp, written and fsync'ed, then renamed to path; the folder is fsync'ed after.
Status WriteDurably(const fs::path& path, const std::string& bytes) {
  const std::string tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::IoError("cannot write " + tmp + ": " + Errno());
  auto fail = [&](const std::string& what) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    return Status::IoError(what + tmp + ": " + std::strerror(err));
  };
  if (!WriteAll(fd, bytes.data(), bytes.size())) return fail("cannot write ");
  if (::fsync(fd) != 0) return fail("cannot sync ");
  const int rc = ::close(fd);
  if (rc != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return Status::IoError("cannot write " + tmp + ": " + std::strerror(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return Status::IoError("cannot rename " + tmp + " to " + path.string() + ": " +
                           std::strerror(err));
  }
  return SyncDir(path.parent_path());
}

// The iteration in a name "checkpoint_<digits>.pb", or -1 for any other name.
int64_t IterationOf(const std::string& name) {
  static constexpr char kPrefix[] = "checkpoint_";
  static constexpr char kSuffix[] = ".pb";
  const std::size_t p = sizeof(kPrefix) - 1, s = sizeof(kSuffix) - 1;
  if (name.size() <= p + s || name.compare(0, p, kPrefix) != 0 ||
      name.compare(name.size() - s, s, kSuffix) != 0)
    return -1;
  const std::string digits = name.substr(p, name.size() - p - s);
  if (digits.size() > 18 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stoll(digits);
}

StatusOr<std::string> ReadFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return Status::NotFound("checkpoint " + path + " is missing");
    return Status::IoError("cannot read " + path + ": " + Errno());
  }
  std::string bytes;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string err = Errno();
      ::close(fd);
      return Status::IoError("cannot read " + path + ": " + err);
    }
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return bytes;
}

StatusOr<proto::Checkpoint> ReadCheckpointFile(const std::string& path) {
  auto file = ReadFile(path);
  if (!file.ok()) return file.status();
  const std::string& bytes = file.value();
  auto corrupt = [&](const std::string& why) {
    return Status::Corrupt("checkpoint " + path + " is corrupt: " + why);
  };
  if (bytes.empty()) return corrupt("the file is empty");
  const std::size_t magic = std::min<std::size_t>(bytes.size(), 8);
  if (bytes.compare(0, magic, kCheckpointMagic, magic) != 0)
    return corrupt(
        "no COPOCKPT header (not a checkpoint, or one from before checksummed checkpoints)");
  if (bytes.size() < kCheckpointHeaderBytes)
    return corrupt("truncated header (" + std::to_string(bytes.size()) + " of " +
                   std::to_string(kCheckpointHeaderBytes) + " bytes)");
  const uint32_t format = static_cast<uint32_t>(GetLe(bytes, 8, 4));
  if (format != kCheckpointFormat)
    return Status::Refused("checkpoint " + path + " has format version " + std::to_string(format) +
                           "; this build reads version " + std::to_string(kCheckpointFormat));
  const uint32_t stored_crc = static_cast<uint32_t>(GetLe(bytes, 12, 4));
  const uint64_t length = GetLe(bytes, 16, 8);
  const uint64_t there = bytes.size() - kCheckpointHeaderBytes;
  if (length > there)
    return corrupt("truncated (" + std::to_string(there) + " of " + std::to_string(length) +
                   " payload bytes)");
  if (length < there)
    return corrupt(std::to_string(there - length) + " bytes after the " + std::to_string(length) +
                   "-byte payload");
  const std::string payload = bytes.substr(kCheckpointHeaderBytes);
  const uint32_t crc = Crc32(payload);
  if (crc != stored_crc) {
    char why[96];
    std::snprintf(why, sizeof why, "CRC-32 mismatch (stored %08x, computed %08x)", stored_crc, crc);
    return corrupt(why);
  }
  proto::Checkpoint ckpt;
  if (!ckpt.ParseFromString(payload)) return corrupt("the payload is not a Checkpoint");
  if (!ckpt.has_algorithm()) return corrupt("the Checkpoint has no algorithm");
  return ckpt;
}

}  // namespace

std::string CheckpointFileName(int64_t iteration) {
  char name[64];
  std::snprintf(name, sizeof(name), "checkpoint_%06lld.pb", static_cast<long long>(iteration));
  return name;
}

Status WriteCheckpoint(const std::string& out_dir, const proto::Checkpoint& ckpt) {
  const fs::path dir = fs::path(out_dir) / "checkpoints";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::IoError("cannot create " + dir.string() + ": " + ec.message());
  std::string payload;
  if (!ckpt.SerializeToString(&payload)) return Status::Invalid("Checkpoint does not serialise");
  std::string bytes(kCheckpointMagic, 8);
  PutLe(kCheckpointFormat, 4, &bytes);
  PutLe(Crc32(payload), 4, &bytes);
  PutLe(payload.size(), 8, &bytes);
  bytes += payload;
  const std::string name = CheckpointFileName(ckpt.iteration());
  // The file first: `latest` never names a checkpoint that is not all on disk.
  if (Status s = WriteDurably(dir / name, bytes); !s.ok()) return s;
  return WriteDurably(dir / "latest", name + "\n");
}

StatusOr<std::vector<int64_t>> ListCheckpointIterations(const std::string& out_dir) {
  const fs::path dir = fs::path(out_dir) / "checkpoints";
  std::vector<int64_t> iterations;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return iterations;
  fs::directory_iterator it(dir, ec);
  if (ec) return Status::IoError("cannot list " + dir.string() + ": " + ec.message());
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    const int64_t i = IterationOf(it->path().filename().string());
    if (i >= 0) iterations.push_back(i);
  }
  if (ec) return Status::IoError("cannot list " + dir.string() + ": " + ec.message());
  std::sort(iterations.begin(), iterations.end());
  return iterations;
}

Status PruneCheckpoints(const std::string& out_dir, int keep) {
  if (keep < 0)
    return Status::Invalid("keep_checkpoints must be >= 0, not " + std::to_string(keep));
  const fs::path dir = fs::path(out_dir) / "checkpoints";
  auto iterations = ListCheckpointIterations(out_dir);
  if (!iterations.ok()) return iterations.status();
  std::string latest, best;
  std::ifstream(dir / "latest") >> latest;
  std::ifstream(dir / "best") >> best;
  auto remove = [&](const fs::path& path) -> Status {
    if (::unlink(path.c_str()) != 0 && errno != ENOENT)
      return Status::IoError("cannot delete " + path.string() + ": " + Errno());
    return Status::Ok();
  };
  const auto& all = iterations.value();
  if (keep > 0 && all.size() > static_cast<std::size_t>(keep)) {
    for (std::size_t i = 0; i + keep < all.size(); ++i) {
      const std::string name = CheckpointFileName(all[i]);
      if (name == latest || name == best) continue;
      if (Status s = remove(dir / name); !s.ok()) return s;
    }
  }
  // Temporary files are only ever left by a writer that died (the results folder has one).
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0 &&
        (name == "latest.tmp" || IterationOf(name.substr(0, name.size() - 4)) >= 0))
      if (Status s = remove(it->path()); !s.ok()) return s;
  }
  return Status::Ok();
}

StatusOr<proto::Checkpoint> ReadLatestCheckpoint(const std::string& out_dir) {
  const fs::path dir = fs::path(out_dir) / "checkpoints";
  std::ifstream latest(dir / "latest");
  std::string name;
  if (!latest || !(latest >> name))
    return Status::NotFound("no checkpoint in " + out_dir + ": " + (dir / "latest").string() +
                            " is missing");
  if (IterationOf(name) < 0)
    return Status::Corrupt("checkpoint index " + (dir / "latest").string() +
                           " is corrupt: it names '" + name + "'");
  return ReadCheckpointFile((dir / name).string());
}

Status MarkBestCheckpoint(const std::string& out_dir, int64_t iteration) {
  const fs::path dir = fs::path(out_dir) / "checkpoints";
  if (Status s = WriteDurably(dir / "best", CheckpointFileName(iteration) + "\n"); !s.ok())
    return s;
  return SyncDir(dir);
}

StatusOr<proto::Checkpoint> ReadCheckpoint(const std::string& path) {
  std::error_code ec;
  fs::path p(path);
  if (!p.has_filename()) p = p.parent_path();  // "run/checkpoints/" is "run/checkpoints"
  if (fs::is_directory(p / "checkpoints", ec)) return ReadLatestCheckpoint(p.string());
  if (fs::is_directory(p, ec) && fs::exists(p / "latest", ec))
    return ReadLatestCheckpoint(p.parent_path().string());
  if (!fs::is_regular_file(p, ec)) {
    if (p.filename() == "best" && fs::is_directory(p.parent_path(), ec))
      return Status::NotFound("no checkpoint at " + path +
                              ": no checkpoint of this trial has a smoothed training success "
                              "(success_rate_smoothed) yet, since no environment episode had "
                              "finished when it was saved");
    return Status::NotFound("no checkpoint at " + path);
  }
  // checkpoints/latest and checkpoints/best hold the name of the file they stand for.
  const std::string leaf = p.filename().string();
  if (leaf == "latest" || leaf == "best") {
    std::string name;
    std::ifstream(p) >> name;
    if (IterationOf(name) < 0)
      return Status::Corrupt("checkpoint index " + p.string() + " is corrupt: it names '" + name +
                             "'");
    return ReadCheckpointFile((p.parent_path() / name).string());
  }
  return ReadCheckpointFile(p.string());
}

}  // namespace copo::learner
