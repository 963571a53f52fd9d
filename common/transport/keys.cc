#include "common/transport/keys.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace copo::transport {
namespace {

namespace fs = std::filesystem;

std::string Errno() { return std::strerror(errno); }

// Creates path with mode 0600 from the start (no window in which the secret is readable),
// refusing to replace an existing file.
Status WriteNewFile(const std::string& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) {
    if (errno == EEXIST) {
      return Status::Invalid("key file " + path + " exists already; not overwriting it");
    }
    return Status::IoError("cannot create key file " + path + ": " + Errno());
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string err = Errno();
      ::close(fd);
      return Status::IoError("cannot write key file " + path + ": " + err);
    }
    done += static_cast<std::size_t>(n);
  }
  // The umask can only take bits away; fchmod makes the mode exact.
  if (::fchmod(fd, mode) != 0 || ::close(fd) != 0) {
    return Status::IoError("cannot finish key file " + path + ": " + Errno());
  }
  return Status::Ok();
}

bool IsZ85Key(const std::string& key) {
  if (key.size() != 40) return false;
  uint8_t raw[32];
  return zmq_z85_decode(raw, key.c_str()) != nullptr;
}

StatusOr<std::string> ReadKeyFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::NotFound("cannot read key file " + path + ": " + Errno());
  std::string line, key;
  int keys = 0;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto last = line.find_last_not_of(" \t\r");
    key = line.substr(first, last - first + 1);
    ++keys;
  }
  if (keys != 1 || !IsZ85Key(key)) {
    return Status::Invalid("key file " + path +
                           " does not hold exactly one 40-character Z85 CURVE key");
  }
  return key;
}

}  // namespace

Status GenerateKeyPair(const std::string& dir, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name[0] == '.') {
    return Status::Invalid("key name '" + name + "' must be a plain file name");
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return Status::NotFound("keys directory " + dir + " does not exist (create it first)");
  }
  char pub[41], sec[41];
  if (zmq_curve_keypair(pub, sec) != 0) {
    return Status::IoError(std::string("cannot make a CURVE key pair: ") +
                           zmq_strerror(zmq_errno()) + " (libzmq built without CURVE?)");
  }
  const std::string base = (fs::path(dir) / name).string();
  // Refuse before writing either, so a half pair is never left behind by a name clash.
  for (const char* ext : {".key", ".pub"}) {
    if (fs::exists(base + ext, ec)) {
      return Status::Invalid("key file " + base + ext + " exists already; not overwriting it");
    }
  }
  Status s = WriteNewFile(
      base + ".key", "# CURVE secret key '" + name + "': keep private\n" + std::string(sec) + "\n",
      0600);
  if (!s.ok()) return s;
  s = WriteNewFile(base + ".pub", "# CURVE public key '" + name + "'\n" + std::string(pub) + "\n",
                   0644);
  if (!s.ok()) {
    fs::remove(base + ".key", ec);
    return s;
  }
  return Status::Ok();
}

bool IsKeyName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.' || name == "learner") return false;
  for (unsigned char c : name)
    if (!std::isalnum(c) && c != '-' && c != '_' && c != '.') return false;
  return true;
}

Status GenerateKeysDir(const std::string& dir, const std::vector<std::string>& clients) {
  for (size_t i = 0; i < clients.size(); ++i) {
    if (!IsKeyName(clients[i]))
      return Status::Invalid("client name '" + clients[i] +
                             "' must be a plain name (letters, digits, '-', '_', '.'; not "
                             "'learner', not starting with '.')");
    for (size_t j = 0; j < i; ++j)
      if (clients[j] == clients[i])
        return Status::Invalid("client name '" + clients[i] + "' is given twice");
  }
  const fs::path root(dir);
  std::error_code ec;
  if (fs::exists(root / "learner.key", ec) || fs::exists(root / "learner.pub", ec))
    return Status::Invalid("keys directory " + dir + " holds keys already; not overwriting them");
  // Only what this call makes is taken back on failure.
  std::vector<fs::path> made;
  for (fs::path p = root; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    made.insert(made.begin(), p);
    if (p == p.parent_path()) break;
  }
  auto undo = [&](Status s) {
    for (auto it = made.rbegin(); it != made.rend(); ++it) fs::remove(*it, ec);
    return s;
  };
  const fs::path authorised = root / kAuthorisedDir;
  for (const fs::path& p : {root, authorised}) {
    if (fs::exists(p, ec)) continue;
    fs::create_directories(p, ec);
    if (ec) return undo(Status::IoError("cannot create " + p.string() + ": " + ec.message()));
    if (std::find(made.begin(), made.end(), p) == made.end()) made.push_back(p);
  }
  // The secrets are 0600 already; 0700 keeps even their names from other users.
  ::chmod(root.c_str(), 0700);
  auto pair = [&](const std::string& name) -> Status {
    if (Status s = GenerateKeyPair(dir, name); !s.ok()) return s;
    made.push_back(root / (name + ".key"));
    made.push_back(root / (name + ".pub"));
    return Status::Ok();
  };
  if (Status s = pair("learner"); !s.ok()) return undo(s);
  for (const std::string& c : clients) {
    if (Status s = pair(c); !s.ok()) return undo(s);
    const fs::path to = authorised / (c + ".pub");
    fs::copy_file(root / (c + ".pub"), to, ec);
    if (ec) return undo(Status::IoError("cannot authorise " + c + ": " + ec.message()));
    made.push_back(to);
  }
  return Status::Ok();
}

StatusOr<std::pair<std::string, std::string>> LoadKeyPair(const std::string& dir,
                                                          const std::string& name) {
  const std::string base = (fs::path(dir) / name).string();
  StatusOr<std::string> pub = ReadKeyFile(base + ".pub");
  if (!pub.ok()) return pub.status();
  StatusOr<std::string> sec = ReadKeyFile(base + ".key");
  if (!sec.ok()) return sec.status();
  char derived[41];
  if (zmq_curve_public(derived, sec.value().c_str()) != 0 || pub.value() != derived) {
    return Status::Invalid("key files " + base + ".pub and " + base +
                           ".key do not belong to the same pair");
  }
  return std::make_pair(pub.value(), sec.value());
}

StatusOr<std::string> LoadPublicKey(const std::string& path) { return ReadKeyFile(path); }

StatusOr<std::vector<std::string>> LoadAuthorisedKeys(const std::string& dir) {
  const fs::path folder = fs::path(dir) / kAuthorisedDir;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return Status::NotFound("authorised keys folder " + folder.string() + " does not exist");
  }
  std::vector<fs::path> files;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".pub") files.push_back(it->path());
  }
  if (ec) return Status::IoError("cannot list " + folder.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<std::string> keys;
  for (const fs::path& p : files) {
    StatusOr<std::string> key = ReadKeyFile(p.string());
    if (!key.ok()) return key.status();
    keys.push_back(key.value());
  }
  return keys;
}

}  // namespace copo::transport
