// CURVE key files, as `copo keygen` writes them and the processes read them.
//
// Layout of a keys directory (TrialConfig.keys_dir):
//
//   keys/
//     learner.key      the learner's secret key (mode 0600)
//     learner.pub      the learner's public key: copy it to every machine that connects
//     worker.key       a client's secret key (one pair per client, or one shared by all)
//     worker.pub
//     authorized/      public keys the server lets in, one <client>.pub per client;
//       worker.pub     an empty folder means: any client that knows learner.pub
//
// Every file holds one 40-character Z85 key on a line of its own; lines starting with '#'
// and blank lines are ignored. Errors name the file.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/status.h"

namespace copo::transport {

// The folder under a keys directory that holds the authorised client public keys.
inline constexpr const char* kAuthorisedDir = "authorized";

// Writes dir/name.key (secret, 0600) and dir/name.pub (public). Refuses a missing dir, a
// name with a '/', and overwriting an existing key.
Status GenerateKeyPair(const std::string& dir, const std::string& name);

// A client key name `copo keygen --client` accepts: letters, digits, '-', '_' and '.', not
// first, and not "learner" (the server's pair).
bool IsKeyName(const std::string& name);

// A whole keys directory: learner.key/.pub and one pair per client, each client's public
// key authorised. Every name is checked before anything is written, and a failure takes
// back whatever this call created, so a refused command leaves nothing in the way of the
// corrected one. `dir` must not hold keys already; it is created with mode 0700 (only its
// owner may read the secrets in it).
Status GenerateKeysDir(const std::string& dir, const std::vector<std::string>& clients);

// {public, secret} from dir/name.pub and dir/name.key; checks that they belong together.
StatusOr<std::pair<std::string, std::string>> LoadKeyPair(const std::string& dir,
                                                          const std::string& name);

// One public key from a .pub file.
StatusOr<std::string> LoadPublicKey(const std::string& path);

// Every dir/authorized/*.pub, sorted by file name. A missing folder is an error; an empty
// one gives an empty list.
StatusOr<std::vector<std::string>> LoadAuthorisedKeys(const std::string& dir);

}  // namespace copo::transport
