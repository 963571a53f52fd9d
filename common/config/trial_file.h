// Trial files: a TrialConfig in protobuf text format (params.txtpb in a results folder).
// Unknown keys and bad values are errors that name the key and the file.
#pragma once

#include <string>

#include "common/status.h"
#include "common/transport/channel.h"
#include "proto/messages.pb.h"

namespace copo::config {

// `path` may also be a results folder: its params.txtpb.
StatusOr<proto::TrialConfig> ReadTrialFile(const std::string& path);
Status WriteTrialFile(const std::string& path, const proto::TrialConfig& trial);

// CURVE settings from a keys directory (common/transport/keys.h layout): the learner is
// the server; a worker is a client named `client` (its <client>.key / .pub).
StatusOr<transport::Security> ServerSecurity(const std::string& keys_dir);
StatusOr<transport::Security> ClientSecurity(const std::string& keys_dir,
                                             const std::string& client = "worker");

}  // namespace copo::config
