// Checkpoint files: out_dir/checkpoints/checkpoint_NNNNNN.pb and out_dir/checkpoints/latest
// (the name of the newest).
//
// A checkpoint file is a 24-byte header, then one serialised proto::Checkpoint:
//   bytes  0..7   the magic "COPOCKPT"
//   bytes  8..11  the format version (kCheckpointFormat), 32-bit little-endian
//   bytes 12..15  zlib's CRC-32 of the payload, 32-bit little-endian
//   bytes 16..23  the payload's length in bytes, 64-bit little-endian
// A file whose magic, version, length or CRC does not match is refused, never half-read.
//
// Writes are durable: a temporary file (<name>.tmp) is written and fsync'ed, renamed into
// place and the folder fsync'ed; the checkpoint first, then `latest`. A failed write removes
// its temporary file and leaves the previous checkpoint and `latest` as they were.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::learner {

inline constexpr char kCheckpointMagic[] = "COPOCKPT";  // 8 bytes on disk, no terminator
inline constexpr uint32_t kCheckpointFormat = 1;
inline constexpr std::size_t kCheckpointHeaderBytes = 24;

// Writes checkpoint_<iteration>.pb and points `latest` at it. Errors name the file and carry
// the system's message ("cannot write <path>.tmp: No space left on device").
Status WriteCheckpoint(const std::string& out_dir, const proto::Checkpoint& ckpt);
// Deletes all but the newest `keep` checkpoint files (by iteration) and any temporary files
// a killed writer left behind; 0 keeps all. The files `latest` and `best` name are never
// deleted.
// Call it after a successful WriteCheckpoint.
Status PruneCheckpoints(const std::string& out_dir, int keep);
// The iterations of the checkpoint files in out_dir/checkpoints, oldest first; empty when
// there is no such folder.
StatusOr<std::vector<int64_t>> ListCheckpointIterations(const std::string& out_dir);

// The newest checkpoint: NotFound when there is none, Corrupt naming the file when it is
// damaged ("checkpoint <path> is corrupt: <why>").
StatusOr<proto::Checkpoint> ReadLatestCheckpoint(const std::string& out_dir);
// A checkpoint file, checkpoints/latest or checkpoints/best, a checkpoints/ folder or a
// results folder (then its latest).
StatusOr<proto::Checkpoint> ReadCheckpoint(const std::string& path);
// checkpoints/best := the checkpoint of `iteration` (the best by success_rate_smoothed so far;
// PruneCheckpoints keeps it).
Status MarkBestCheckpoint(const std::string& out_dir, int64_t iteration);

// The file name of an iteration's checkpoint ("checkpoint_000010.pb").
std::string CheckpointFileName(int64_t iteration);

}  // namespace copo::learner
