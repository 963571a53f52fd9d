// One schema for a trial's settings: every field of TrialConfig (proto/messages.proto, with
// the env and algorithm messages inside) can be set by its dotted path
// (`env.neighbour_radius_m=40`, `algorithm.lcf_learning_rate=3e-4`), from a file (text
// proto, or YAML / JSON through protobuf's JSON mapping), and is checked by one function.
// Unknown names and unparsable values are errors that name the setting and its type.
#pragma once

#include <google/protobuf/message.h>

#include <string>
#include <vector>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::config {

// Sets one field: `assignment` is "path=value". Enums take their names, bools
// true/false/1/0. An unknown path names the closest valid one.
Status SetField(google::protobuf::Message* message, const std::string& assignment);

// Merges a settings file into *trial: .txtpb / .pbtxt / .textproto as protobuf text,
// .yaml / .yml / .json through the JSON mapping (keys are the proto field names).
Status MergeSettingsFile(const std::string& path, proto::TrialConfig* trial);

// Every settable leaf path of a message type, e.g. "env.num_agents" (for help and hints).
std::vector<std::string> SettablePaths(const google::protobuf::Descriptor* type);

// One line per settable path of TrialConfig: "path<TAB>type<TAB>default<TAB>range", the
// range empty where the setting is not a number (copo settings).
std::string DescribeSettings();

// The dotted paths of the fields whose values differ between a and b (set-ness counts
// only through the value: an unset field reads as its default).
std::vector<std::string> DifferingFields(const google::protobuf::Message& a,
                                         const google::protobuf::Message& b);

// Sets every singular field that is unset to its default, recursively, so that the message
// prints whole (a stored trial then does not change when a default does).
void SetDefaultsExplicitly(google::protobuf::Message* message);

// Every check a trial's values must pass before anything starts: the schema's ranges
// (common/config/setting_ranges.h), the learner's address, the streams within the batch.
// The first problem, naming the setting. What depends on the scenario (its spawn capacity)
// the simulator checks.
Status ValidateTrial(const proto::TrialConfig& trial);

}  // namespace copo::config
