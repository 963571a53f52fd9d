// Trial files: a TrialConfig in protobuf text format (params.txtpb in a results folder).
// Unknown keys and bad values are errors that name the key and the file.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "common/transport/channel.h"
#include "proto/messages.pb.h"

namespace copo::config {

// `path` may also be a results folder: its params.txtpb.
StatusOr<proto::TrialConfig> ReadTrialFile(const std::string& path);

// A trial that was stored (a results folder's params.txtpb): as ReadTrialFile, and a field
// the file lacks because it was written before the field existed takes the value the trial
// ran with (the field's stored_default option, proto/options.proto), not today's default.
StatusOr<proto::TrialConfig> ReadStoredTrial(const std::string& path);
// The same on a message already read; returns the paths of the fields it filled.
std::vector<std::string> FillStoredDefaults(google::protobuf::Message* m);
// The inverse: clears every field that holds its stored_default, so that a trial hashes
// (learner/results_files.h TrialId) the same before and after such a field was added.
void ClearStoredDefaults(google::protobuf::Message* m);
Status WriteTrialFile(const std::string& path, const proto::TrialConfig& trial);

// CURVE settings from a keys directory (common/transport/keys.h layout): the learner is
// the server; a worker is a client named `client` (its <client>.key / .pub).
StatusOr<transport::Security> ServerSecurity(const std::string& keys_dir);
StatusOr<transport::Security> ClientSecurity(const std::string& keys_dir,
                                             const std::string& client = "worker");

}  // namespace copo::config
