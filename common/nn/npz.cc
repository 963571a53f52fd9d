#include "common/nn/npz.h"

#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace copo::nn {
namespace {

// The zip structures used here (PKWARE APPNOTE 4.3): local file header, central
// directory header, end of central directory, and the zip64 extra field numpy writes.
constexpr uint32_t kLocalSig = 0x04034b50;
constexpr uint32_t kCentralSig = 0x02014b50;
constexpr uint32_t kEndSig = 0x06054b50;
constexpr uint16_t kZip64Extra = 0x0001;
constexpr uint16_t kStored = 0, kDeflated = 8;

uint16_t Le16(const unsigned char* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }
uint32_t Le32(const unsigned char* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
uint64_t Le64(const unsigned char* p) {
  return static_cast<uint64_t>(Le32(p)) | static_cast<uint64_t>(Le32(p + 4)) << 32;
}
void Put16(std::string* s, uint16_t v) {
  s->push_back(static_cast<char>(v & 0xff));
  s->push_back(static_cast<char>(v >> 8));
}
void Put32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// Replaces 0xffffffff sizes / offset by their zip64 values, in the order the format gives.
void ApplyZip64(const unsigned char* extra, size_t len, uint64_t* usize, uint64_t* csize,
                uint64_t* offset) {
  size_t i = 0;
  while (i + 4 <= len) {
    const uint16_t id = Le16(extra + i), n = Le16(extra + i + 2);
    if (i + 4 + n > len) return;
    if (id == kZip64Extra) {
      const unsigned char* p = extra + i + 4;
      size_t k = 0;
      for (uint64_t* field : {usize, csize, offset}) {
        if (field && *field == 0xffffffffu && k + 8 <= n) {
          *field = Le64(p + k);
          k += 8;
        }
      }
      return;
    }
    i += 4 + n;
  }
}

// Parses a .npy member: float32, little-endian, any shape, either order.
Status ParseNpy(const std::string& bytes, const std::string& what, NpyArray* out) {
  auto bad = [&](const std::string& why) { return Status::Invalid(what + ": " + why); };
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0)
    return bad("not a .npy array");
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  const int major = u[6];
  size_t header_len, start;
  if (major == 1) {
    header_len = Le16(u + 8);
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) return bad("truncated .npy header");
    header_len = Le32(u + 8);
    start = 12;
  } else {
    return bad("unknown .npy version " + std::to_string(major));
  }
  if (start + header_len > bytes.size()) return bad("truncated .npy header");
  const std::string header = bytes.substr(start, header_len);
  auto value_of = [&](const std::string& key) -> std::string {
    const size_t k = header.find("'" + key + "'");
    if (k == std::string::npos) return "";
    size_t v = header.find(':', k);
    if (v == std::string::npos) return "";
    ++v;
    while (v < header.size() && header[v] == ' ') ++v;
    if (v < header.size() && header[v] == '(') return header.substr(v, header.find(')', v) - v + 1);
    const size_t end = header.find_first_of(",}", v);
    return header.substr(v, end - v);
  };
  const std::string descr = value_of("descr");
  if (descr != "'<f4'" && descr != "'=f4'")
    return bad("dtype " + descr + " is not little-endian float32 ('<f4')");
  const bool fortran = value_of("fortran_order") == "True";
  const std::string shape = value_of("shape");
  if (shape.empty() || shape.front() != '(') return bad("no shape in the .npy header");
  out->shape.clear();
  std::stringstream ss(shape.substr(1, shape.size() - 2));
  std::string dim;
  int64_t count = 1;
  while (std::getline(ss, dim, ',')) {
    if (dim.find_first_not_of(' ') == std::string::npos) continue;
    const int64_t d = std::stoll(dim);
    if (d < 0 || d > (int64_t{1} << 31)) return bad("bad dimension " + dim);
    out->shape.push_back(d);
    count *= d;
  }
  const size_t data_start = start + header_len;
  if (bytes.size() - data_start != static_cast<size_t>(count) * 4)
    return bad("holds " + std::to_string(bytes.size() - data_start) + " data bytes, its shape " +
               shape + " needs " + std::to_string(count * 4));
  std::vector<float> raw(count);
  if (count > 0) std::memcpy(raw.data(), bytes.data() + data_start, count * 4);
  if (!fortran || out->shape.size() < 2) {
    out->data = std::move(raw);
    return Status::Ok();
  }
  // Fortran order: the first index varies fastest; reorder to C order.
  const size_t rank = out->shape.size();
  out->data.assign(count, 0.0f);
  std::vector<int64_t> idx(rank, 0);
  for (int64_t f = 0; f < count; ++f) {
    int64_t c = 0;
    for (size_t r = 0; r < rank; ++r) c = c * out->shape[r] + idx[r];
    out->data[c] = raw[f];
    for (size_t r = 0; r < rank && ++idx[r] == out->shape[r]; ++r) idx[r] = 0;
  }
  return Status::Ok();
}

std::string NpyBytes(const NpyArray& a) {
  std::string shape = "(";
  for (size_t i = 0; i < a.shape.size(); ++i) {
    shape += std::to_string(a.shape[i]);
    if (a.shape.size() == 1 || i + 1 < a.shape.size()) shape += ",";
    if (i + 1 < a.shape.size()) shape += " ";
  }
  shape += ")";
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  // Version 1.0: magic, version, 2-byte header length; the total is padded to 64 bytes.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  Put16(&out, static_cast<uint16_t>(header.size()));
  out += header;
  out.append(reinterpret_cast<const char*>(a.data.data()), a.data.size() * sizeof(float));
  return out;
}

}  // namespace

int64_t NpyArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

StatusOr<NpzArchive> ReadNpz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("cannot open " + path);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto* u = reinterpret_cast<const unsigned char*>(file.data());
  auto bad = [&](const std::string& why) { return Status::Invalid(path + ": " + why); };

  // The end-of-central-directory record is in the last 64 KiB (its comment is < 64 KiB).
  if (file.size() < 22) return bad("not a .npz (zip) file");
  size_t end = std::string::npos;
  for (size_t i = file.size() - 22 + 1; i-- > 0 && file.size() - i <= 22 + 65535;) {
    if (Le32(u + i) == kEndSig) {
      end = i;
      break;
    }
  }
  if (end == std::string::npos) return bad("not a .npz (zip) file");
  const uint16_t entries = Le16(u + end + 10);
  size_t cd = Le32(u + end + 16);
  NpzArchive archive;
  for (int e = 0; e < entries; ++e) {
    if (cd + 46 > file.size() || Le32(u + cd) != kCentralSig)
      return bad("corrupt central directory");
    const uint16_t method = Le16(u + cd + 10);
    const uint32_t crc = Le32(u + cd + 16);
    uint64_t csize = Le32(u + cd + 20), usize = Le32(u + cd + 24);
    const uint16_t name_len = Le16(u + cd + 28), extra_len = Le16(u + cd + 30),
                   comment_len = Le16(u + cd + 32);
    uint64_t offset = Le32(u + cd + 42);
    if (cd + 46 + name_len + extra_len > file.size()) return bad("corrupt central directory");
    std::string name(file.data() + cd + 46, name_len);
    ApplyZip64(u + cd + 46 + name_len, extra_len, &usize, &csize, &offset);
    cd += 46 + name_len + extra_len + comment_len;

    if (offset + 30 > file.size() || Le32(u + offset) != kLocalSig)
      return bad("member " + name + ": corrupt local header");
    const size_t data = offset + 30 + Le16(u + offset + 26) + Le16(u + offset + 28);
    if (data + csize > file.size()) return bad("member " + name + " is truncated");
    std::string bytes;
    if (method == kStored) {
      bytes.assign(file.data() + data, csize);
    } else if (method == kDeflated) {
      bytes.resize(usize);
      z_stream zs{};
      if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) return bad("zlib init failed");
      zs.next_in = const_cast<Bytef*>(u + data);
      zs.avail_in = static_cast<uInt>(csize);
      zs.next_out = reinterpret_cast<Bytef*>(bytes.data());
      zs.avail_out = static_cast<uInt>(usize);
      const int rc = inflate(&zs, Z_FINISH);
      const uint64_t produced = zs.total_out;
      inflateEnd(&zs);
      if (rc != Z_STREAM_END || produced != usize)
        return bad("member " + name + ": corrupt deflate data");
    } else {
      return bad("member " + name + ": unsupported compression method " + std::to_string(method));
    }
    if (crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())) !=
        crc)
      return bad("member " + name + ": CRC mismatch (corrupt file)");
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0)
      name.resize(name.size() - 4);
    NpyArray array;
    if (Status s = ParseNpy(bytes, path + " member " + name, &array); !s.ok()) return s;
    archive[name] = std::move(array);
  }
  return archive;
}

Status WriteNpz(const std::string& path, const NpzArchive& archive) {
  std::string out, central;
  uint16_t count = 0;
  for (const auto& [name, array] : archive) {
    if (static_cast<int64_t>(array.data.size()) != array.size())
      return Status::Invalid("array " + name + ": data size does not match its shape");
    const std::string member = name + ".npy";
    const std::string raw = NpyBytes(array);
    uLongf bound = compressBound(raw.size());
    std::string packed(bound, '\0');
    z_stream zs{};
    if (deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) !=
        Z_OK)
      return Status::IoError("zlib init failed");
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    zs.avail_in = static_cast<uInt>(raw.size());
    zs.next_out = reinterpret_cast<Bytef*>(packed.data());
    zs.avail_out = static_cast<uInt>(bound);
    const int rc = deflate(&zs, Z_FINISH);
    packed.resize(zs.total_out);
    deflateEnd(&zs);
    if (rc != Z_STREAM_END) return Status::IoError("zlib deflate failed for " + name);
    const uint32_t crc =
        crc32(0L, reinterpret_cast<const Bytef*>(raw.data()), static_cast<uInt>(raw.size()));
    const uint32_t offset = static_cast<uint32_t>(out.size());
    // Fixed fields shared by the local and the central header: version needed 2.0, no
    // flags, deflated, 1980-01-01 00:00, crc, sizes, name length.
    auto common = [&](std::string* s) {
      Put16(s, 20);
      Put16(s, 0);
      Put16(s, kDeflated);
      Put16(s, 0);
      Put16(s, 0x21);
      Put32(s, crc);
      Put32(s, static_cast<uint32_t>(packed.size()));
      Put32(s, static_cast<uint32_t>(raw.size()));
      Put16(s, static_cast<uint16_t>(member.size()));
      Put16(s, 0);
    };
    Put32(&out, kLocalSig);
    common(&out);
    out += member;
    out += packed;
    Put32(&central, kCentralSig);
    Put16(&central, 20);  // made by
    common(&central);
    Put16(&central, 0);  // comment
    Put16(&central, 0);  // disk
    Put16(&central, 0);  // internal attributes
    Put32(&central, 0);  // external attributes
    Put32(&central, offset);
    central += member;
    ++count;
  }
  const uint32_t cd_offset = static_cast<uint32_t>(out.size());
  out += central;
  Put32(&out, kEndSig);
  Put16(&out, 0);
  Put16(&out, 0);
  Put16(&out, count);
  Put16(&out, count);
  Put32(&out, static_cast<uint32_t>(central.size()));
  Put32(&out, cd_offset);
  Put16(&out, 0);

  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Status::IoError("cannot write " + tmp);
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!f.flush()) return Status::IoError("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return Status::IoError("cannot rename " + tmp + " to " + path);
  return Status::Ok();
}

}  // namespace copo::nn
