// NumPy .npz archives of float32 arrays: the format the CoPO authors published their
// MetaDrive populations in (a zip of .npy files, stored or deflated). Only what policy
// import / export needs: little-endian float32 arrays of any rank, C or Fortran order.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/status.h"

namespace copo::nn {

struct NpyArray {
  std::vector<int64_t> shape;
  std::vector<float> data;  // C (row-major) order whatever the file's order
  int64_t size() const;
};

// Array name (the member name without ".npy") -> array, sorted by name.
using NpzArchive = std::map<std::string, NpyArray>;

// Reads every member. An error names the file and what is wrong (not a zip, a member
// that is not float32 .npy, a CRC mismatch, a truncated member).
StatusOr<NpzArchive> ReadNpz(const std::string& path);
// Writes the archive (members deflated, as numpy.savez_compressed does); the file is
// written whole to a temporary name, then renamed.
Status WriteNpz(const std::string& path, const NpzArchive& archive);

}  // namespace copo::nn
