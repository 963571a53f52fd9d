#include "common/config/trial_settings.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/config/setting_ranges.h"
#include "common/strings.h"

namespace copo::config {
namespace {

namespace pb = google::protobuf;
using FD = pb::FieldDescriptor;

std::string TypeName(const FD* f) {
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
      return "a whole number (32-bit)";
    case FD::CPPTYPE_INT64:
      return "a whole number (64-bit)";
    case FD::CPPTYPE_UINT32:
      return "a non-negative whole number (32-bit)";
    case FD::CPPTYPE_UINT64:
      return "a non-negative whole number (64-bit)";
    case FD::CPPTYPE_FLOAT:
    case FD::CPPTYPE_DOUBLE:
      return "a number";
    case FD::CPPTYPE_BOOL:
      return "true or false";
    case FD::CPPTYPE_STRING:
      return "text";
    case FD::CPPTYPE_ENUM: {
      std::string names;
      for (int i = 0; i < f->enum_type()->value_count(); ++i)
        names += (i ? ", " : "") + f->enum_type()->value(i)->name();
      return "one of " + names;
    }
    case FD::CPPTYPE_MESSAGE:
      return "a group of settings";
  }
  return "?";
}

// The settable path nearest to a mistyped one. An abbreviation (lcf_lr for
// lcf_learning_rate: its letters in order, the same first letter) beats edit distance.
std::string Closest(const std::string& path, const pb::Descriptor* root) {
  auto leaf = [](const std::string& p) { return p.substr(p.rfind('.') + 1); };
  auto prefix = [](const std::string& p) {
    const size_t dot = p.rfind('.');
    return dot == std::string::npos ? std::string() : p.substr(0, dot);
  };
  auto abbreviates = [](const std::string& a, const std::string& full) {
    if (a.empty() || full.empty() || a[0] != full[0]) return false;
    size_t k = 0;
    for (char c : full)
      if (k < a.size() && c == a[k]) ++k;
    return k == a.size();
  };
  std::string best;
  double best_score = 1e9;
  for (const std::string& p : SettablePaths(root)) {
    double score = static_cast<double>(EditDistance(path, p));
    if (prefix(p) == prefix(path) && abbreviates(leaf(path), leaf(p)))
      score = 0.01 * static_cast<double>(leaf(p).size());
    if (score < best_score) best_score = score, best = p;
  }
  return best;
}

bool ParseInteger(const std::string& text, bool is_unsigned, long double lo, long double hi,
                  long double* out) {
  if (text.empty()) return false;
  const bool negative = text[0] == '-';
  if (is_unsigned && negative) return false;
  const size_t start = (negative || text[0] == '+') ? 1 : 0;
  if (start == text.size() || text.find_first_not_of("0123456789", start) != std::string::npos)
    return false;
  errno = 0;
  const long double v = is_unsigned
                            ? static_cast<long double>(std::strtoull(text.c_str(), nullptr, 10))
                            : static_cast<long double>(std::strtoll(text.c_str(), nullptr, 10));
  if (errno == ERANGE || v < lo || v > hi) return false;
  *out = v;
  return true;
}

}  // namespace

std::vector<std::string> SettablePaths(const pb::Descriptor* type) {
  std::vector<std::string> out;
  for (int i = 0; i < type->field_count(); ++i) {
    const FD* f = type->field(i);
    if (f->is_repeated()) continue;
    if (f->cpp_type() == FD::CPPTYPE_MESSAGE) {
      for (const std::string& sub : SettablePaths(f->message_type()))
        out.push_back(f->name() + "." + sub);
    } else {
      out.push_back(f->name());
    }
  }
  return out;
}

Status SetField(pb::Message* message, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    return Status::Invalid("setting '" + assignment + "' is not of the form path=value");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const pb::Descriptor* root = message->GetDescriptor();
  pb::Message* m = message;
  std::stringstream parts(path);
  std::string name;
  std::vector<std::string> names;
  while (std::getline(parts, name, '.')) names.push_back(name);
  const FD* f = nullptr;
  for (size_t k = 0; k < names.size(); ++k) {
    f = m->GetDescriptor()->FindFieldByName(names[k]);
    const bool last = k + 1 == names.size();
    if (!f || f->is_repeated() || (last == (f->cpp_type() == FD::CPPTYPE_MESSAGE))) {
      const std::string hint = Closest(path, root);
      return Status::Invalid("unknown setting '" + path + "'" +
                             (hint.empty() ? "" : " (did you mean " + hint + "?)"));
    }
    if (!last) m = m->GetReflection()->MutableMessage(m, f);
  }
  const pb::Reflection* r = m->GetReflection();
  auto bad = [&] {
    const std::optional<SettingRange> range = RangeOf(f);
    return Status::Invalid("setting " + path + "=" + text + ": expected " + TypeName(f) +
                           (range ? " in " + DescribeRange(f, *range) : ""));
  };
  long double v = 0;
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
      if (!ParseInteger(text, false, std::numeric_limits<int32_t>::min(),
                        std::numeric_limits<int32_t>::max(), &v))
        return bad();
      r->SetInt32(m, f, static_cast<int32_t>(v));
      break;
    case FD::CPPTYPE_INT64:
      if (!ParseInteger(text, false, static_cast<long double>(std::numeric_limits<int64_t>::min()),
                        static_cast<long double>(std::numeric_limits<int64_t>::max()), &v))
        return bad();
      r->SetInt64(m, f, static_cast<int64_t>(std::strtoll(text.c_str(), nullptr, 10)));
      break;
    case FD::CPPTYPE_UINT32:
      if (!ParseInteger(text, true, 0, std::numeric_limits<uint32_t>::max(), &v)) return bad();
      r->SetUInt32(m, f, static_cast<uint32_t>(v));
      break;
    case FD::CPPTYPE_UINT64:
      if (!ParseInteger(text, true, 0,
                        static_cast<long double>(std::numeric_limits<uint64_t>::max()), &v))
        return bad();
      r->SetUInt64(m, f, std::strtoull(text.c_str(), nullptr, 10));
      break;
    case FD::CPPTYPE_FLOAT:
    case FD::CPPTYPE_DOUBLE: {
      char* end = nullptr;
      errno = 0;
      const double d = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(d)) return bad();
      if (f->cpp_type() == FD::CPPTYPE_FLOAT)
        r->SetFloat(m, f, static_cast<float>(d));
      else
        r->SetDouble(m, f, d);
      break;
    }
    case FD::CPPTYPE_BOOL:
      if (text == "true" || text == "1")
        r->SetBool(m, f, true);
      else if (text == "false" || text == "0")
        r->SetBool(m, f, false);
      else
        return bad();
      break;
    case FD::CPPTYPE_STRING:
      r->SetString(m, f, text);
      break;
    case FD::CPPTYPE_ENUM: {
      std::string upper = text;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const pb::EnumValueDescriptor* e = f->enum_type()->FindValueByName(upper);
      if (!e) return bad();
      r->SetEnum(m, f, e);
      break;
    }
    case FD::CPPTYPE_MESSAGE:
      return bad();
  }
  return Status::Ok();
}

namespace {

// YAML -> JSON text, scalars as JSON numbers / booleans where they read as such, so that
// protobuf's JSON parser does the type checks (and names unknown keys).
void ToJson(const YAML::Node& n, std::string* out) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      *out += '{';
      bool first = true;
      for (const auto& kv : n) {
        if (!first) *out += ',';
        first = false;
        ToJson(YAML::Node(kv.first.as<std::string>()), out);
        *out += ':';
        ToJson(kv.second, out);
      }
      *out += '}';
      break;
    }
    case YAML::NodeType::Sequence: {
      *out += '[';
      for (size_t i = 0; i < n.size(); ++i) {
        if (i) *out += ',';
        ToJson(n[i], out);
      }
      *out += ']';
      break;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = n.Scalar();
      char* end = nullptr;
      (void)std::strtod(s.c_str(), &end);
      const bool number = !s.empty() && *end == '\0' && n.Tag() != "!" &&
                          s.find_first_of("0123456789") != std::string::npos;
      if (number || s == "true" || s == "false") {
        *out += s;
      } else {
        *out += '"';
        for (char c : s) {
          if (c == '"' || c == '\\') *out += '\\';
          *out += c;
        }
        *out += '"';
      }
      break;
    }
    default:
      *out += "null";
  }
}

}  // namespace

Status MergeSettingsFile(const std::string& path, proto::TrialConfig* trial) {
  const std::string ext = std::filesystem::path(path).extension().string();
  std::ifstream f(path);
  if (!f) return Status::NotFound("cannot read settings file " + path);
  std::stringstream text;
  text << f.rdbuf();
  if (ext == ".txtpb" || ext == ".pbtxt" || ext == ".textproto") {
    class Collector : public pb::io::ErrorCollector {
     public:
      void AddError(int line, int column, const std::string& message) override {
        if (error.empty())
          error = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) +
                  ": " + message;
      }
      std::string error;
    } errors;
    pb::TextFormat::Parser parser;
    parser.RecordErrorsTo(&errors);
    proto::TrialConfig parsed;
    if (!parser.ParseFromString(text.str(), &parsed))
      return Status::Invalid(path + ": " + errors.error);
    trial->MergeFrom(parsed);
    return Status::Ok();
  }
  if (ext != ".yaml" && ext != ".yml" && ext != ".json")
    return Status::Invalid(path + ": a settings file ends in .txtpb, .yaml, .yml or .json");
  std::string json;
  try {
    const YAML::Node root = YAML::Load(text.str());
    if (!root.IsMap()) return Status::Invalid(path + ": expected a mapping of settings");
    ToJson(root, &json);
  } catch (const YAML::Exception& e) {
    return Status::Invalid(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  proto::TrialConfig parsed;
  pb::util::JsonParseOptions opt;
  opt.ignore_unknown_fields = false;
  const auto st = pb::util::JsonStringToMessage(json, &parsed, opt);
  if (!st.ok()) return Status::Invalid(path + ": " + std::string(st.message()));
  trial->MergeFrom(parsed);
  return Status::Ok();
}

namespace {

void Differ(const pb::Message& a, const pb::Message& b, const std::string& prefix,
            std::vector<std::string>* out) {
  const pb::Descriptor* d = a.GetDescriptor();
  const pb::Reflection* ra = a.GetReflection();
  const pb::Reflection* rb = b.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FD* f = d->field(i);
    const std::string name = prefix + f->name();
    if (f->is_repeated()) {
      if (ra->FieldSize(a, f) != rb->FieldSize(b, f)) out->push_back(name);
      continue;
    }
    switch (f->cpp_type()) {
      case FD::CPPTYPE_MESSAGE:
        Differ(ra->GetMessage(a, f), rb->GetMessage(b, f), name + ".", out);
        break;
#define COPO_DIFFER(TYPE, Getter)                                   \
  case FD::CPPTYPE_##TYPE:                                          \
    if (ra->Getter(a, f) != rb->Getter(b, f)) out->push_back(name); \
    break;
        COPO_DIFFER(INT32, GetInt32)
        COPO_DIFFER(INT64, GetInt64)
        COPO_DIFFER(UINT32, GetUInt32)
        COPO_DIFFER(UINT64, GetUInt64)
        COPO_DIFFER(FLOAT, GetFloat)
        COPO_DIFFER(DOUBLE, GetDouble)
        COPO_DIFFER(BOOL, GetBool)
        COPO_DIFFER(STRING, GetString)
        COPO_DIFFER(ENUM, GetEnumValue)
#undef COPO_DIFFER
    }
  }
}

}  // namespace

std::string DescribeSettings() {
  proto::TrialConfig defaults;
  SetDefaultsExplicitly(&defaults);
  std::string out;
  for (const std::string& path : SettablePaths(defaults.GetDescriptor())) {
    const pb::Message* m = &defaults;
    std::stringstream parts(path);
    std::string name;
    const FD* f = nullptr;
    while (std::getline(parts, name, '.')) {
      f = m->GetDescriptor()->FindFieldByName(name);
      if (f->cpp_type() == FD::CPPTYPE_MESSAGE) m = &m->GetReflection()->GetMessage(*m, f);
    }
    std::string value;
    pb::TextFormat::PrintFieldValueToString(*m, f, -1, &value);
    std::string type = f->cpp_type() == FD::CPPTYPE_ENUM ? TypeName(f) : f->type_name();
    const std::optional<SettingRange> range = RangeOf(f);
    out +=
        path + "\t" + type + "\t" + value + "\t" + (range ? DescribeRange(f, *range) : "") + "\n";
  }
  return out;
}

std::vector<std::string> DifferingFields(const pb::Message& a, const pb::Message& b) {
  std::vector<std::string> out;
  Differ(a, b, "", &out);
  return out;
}

void SetDefaultsExplicitly(pb::Message* m) {
  const pb::Descriptor* d = m->GetDescriptor();
  const pb::Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FD* f = d->field(i);
    if (f->is_repeated() || f->containing_oneof()) continue;
    switch (f->cpp_type()) {
      case FD::CPPTYPE_MESSAGE:
        SetDefaultsExplicitly(r->MutableMessage(m, f));
        break;
#define COPO_DEFAULT(TYPE, Get, Set)                      \
  case FD::CPPTYPE_##TYPE:                                \
    if (!r->HasField(*m, f)) r->Set(m, f, r->Get(*m, f)); \
    break;
        COPO_DEFAULT(INT32, GetInt32, SetInt32)
        COPO_DEFAULT(INT64, GetInt64, SetInt64)
        COPO_DEFAULT(UINT32, GetUInt32, SetUInt32)
        COPO_DEFAULT(UINT64, GetUInt64, SetUInt64)
        COPO_DEFAULT(FLOAT, GetFloat, SetFloat)
        COPO_DEFAULT(DOUBLE, GetDouble, SetDouble)
        COPO_DEFAULT(BOOL, GetBool, SetBool)
        COPO_DEFAULT(STRING, GetString, SetString)
        COPO_DEFAULT(ENUM, GetEnum, SetEnum)
#undef COPO_DEFAULT
    }
  }
}

Status ValidateTrial(const proto::TrialConfig& t) {
  // The learner binds two TCP ports (learner_port and the next): another transport would
  // bind nothing the workers can find.
  const std::string& address = t.learner_address();
  const std::string host = address.rfind("tcp://", 0) == 0 ? address.substr(6) : "";
  const bool bracketed = !host.empty() && host.front() == '[' && host.back() == ']';
  if (host.empty() || (!bracketed && host.find_first_of(":/[]") != std::string::npos))
    return Status::Invalid("learner_address '" + t.learner_address() +
                           "' must be tcp://HOST (an address or interface, no port: the "
                           "learner binds learner_port and the one after it)");
  if (Status s = CheckRanges(t); !s.ok()) return s;
  // Each stream samples part of every batch.
  if (t.rollout_streams() > t.train_batch_env_steps())
    return Status::Invalid(
        "rollout_streams = " + std::to_string(t.rollout_streams()) +
        " exceeds train_batch_env_steps = " + std::to_string(t.train_batch_env_steps()) +
        " (each stream samples part of every batch)");
  return Status::Ok();
}

}  // namespace copo::config
