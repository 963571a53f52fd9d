// The ranges of the numeric settings, read from the schema: each number field of a trial's
// settings carries its own (min) and (max) options (proto/options.proto), so that the
// checks, the error messages and docs/settings.md come from one place. Only checks that
// depend on the scenario (its spawn capacity) or on another field stay with their callers.
#pragma once

#include <google/protobuf/message.h>

#include <optional>
#include <string>
#include <vector>

#include "common/status.h"

namespace copo::config {

struct SettingRange {
  double min = 0, max = 0;
  bool min_exclusive = false, max_exclusive = false;
};

// The range of a number field, or nothing when the schema gives it none.
std::optional<SettingRange> RangeOf(const google::protobuf::FieldDescriptor* field);

// "1 .. 100000", "(0, 1]": the range as the messages and docs/settings.md print it, in the
// field's own type (whole numbers for the integer fields).
std::string DescribeRange(const google::protobuf::FieldDescriptor* field, const SettingRange& r);

// The first number field of `message` (recursively, unset fields at their defaults) that
// lies outside its range: "PREFIXpath = value is out of range lo .. hi".
Status CheckRanges(const google::protobuf::Message& message, const std::string& prefix = "");

// What is wrong with the range options of a settings schema, one line per field: a number
// field without both ends, a range on a field that is not a number (naming it), an empty
// range, a default outside its range. Empty when the schema is sound.
std::vector<std::string> RangeSchemaProblems(const google::protobuf::Descriptor* type,
                                             const std::string& prefix = "");

}  // namespace copo::config
