#include "common/config/setting_ranges.h"

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "proto/options.pb.h"

namespace copo::config {
namespace {

namespace pb = google::protobuf;
using FD = pb::FieldDescriptor;

bool IsNumber(const FD* f) {
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
    case FD::CPPTYPE_INT64:
    case FD::CPPTYPE_UINT32:
    case FD::CPPTYPE_UINT64:
    case FD::CPPTYPE_FLOAT:
    case FD::CPPTYPE_DOUBLE:
      return true;
    default:
      return false;
  }
}

bool HasRangeOption(const FD* f) {
  const pb::FieldOptions& o = f->options();
  return o.HasExtension(proto::min) || o.HasExtension(proto::max) ||
         o.HasExtension(proto::min_exclusive) || o.HasExtension(proto::max_exclusive);
}

// A bound in the field's type: an integer field's bound clamped to what the type holds
// (a uint64's 2^64 - 1 is no double), so that it prints as the whole number it stands for.
std::string Number(const FD* f, long double v) {
  char buf[64];
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
    case FD::CPPTYPE_INT64:
      v = std::min<long double>(v, static_cast<long double>(std::numeric_limits<int64_t>::max()));
      std::snprintf(buf, sizeof(buf), "%lld", static_cast<long long>(v));
      return buf;
    case FD::CPPTYPE_UINT32:
    case FD::CPPTYPE_UINT64:
      if (v >= static_cast<long double>(std::numeric_limits<uint64_t>::max()))
        return std::to_string(std::numeric_limits<uint64_t>::max());
      std::snprintf(buf, sizeof(buf), "%llu", static_cast<unsigned long long>(v));
      return buf;
    default:
      std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
      return buf;
  }
}

long double Value(const pb::Message& m, const FD* f) {
  const pb::Reflection* r = m.GetReflection();
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
      return r->GetInt32(m, f);
    case FD::CPPTYPE_INT64:
      return static_cast<long double>(r->GetInt64(m, f));
    case FD::CPPTYPE_UINT32:
      return r->GetUInt32(m, f);
    case FD::CPPTYPE_UINT64:
      return static_cast<long double>(r->GetUInt64(m, f));
    case FD::CPPTYPE_FLOAT:
      return r->GetFloat(m, f);
    case FD::CPPTYPE_DOUBLE:
      return r->GetDouble(m, f);
    default:
      return 0;
  }
}

// The value an unset field reads.
long double DefaultOf(const FD* f) {
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
      return f->default_value_int32();
    case FD::CPPTYPE_INT64:
      return static_cast<long double>(f->default_value_int64());
    case FD::CPPTYPE_UINT32:
      return f->default_value_uint32();
    case FD::CPPTYPE_UINT64:
      return static_cast<long double>(f->default_value_uint64());
    case FD::CPPTYPE_FLOAT:
      return f->default_value_float();
    case FD::CPPTYPE_DOUBLE:
      return f->default_value_double();
    default:
      return 0;
  }
}

bool Within(long double v, const SettingRange& r) {
  // NaN fails both comparisons, so it is never within.
  const bool above = r.min_exclusive ? v > r.min : v >= r.min;
  const bool below = r.max_exclusive ? v < r.max : v <= r.max;
  return above && below;
}

}  // namespace

std::optional<SettingRange> RangeOf(const FD* f) {
  const pb::FieldOptions& o = f->options();
  if (!IsNumber(f) || !o.HasExtension(proto::min) || !o.HasExtension(proto::max))
    return std::nullopt;
  SettingRange r;
  r.min = o.GetExtension(proto::min);
  r.max = o.GetExtension(proto::max);
  r.min_exclusive = o.GetExtension(proto::min_exclusive);
  r.max_exclusive = o.GetExtension(proto::max_exclusive);
  return r;
}

std::string DescribeRange(const FD* f, const SettingRange& r) {
  const std::string lo = Number(f, r.min), hi = Number(f, r.max);
  if (!r.min_exclusive && !r.max_exclusive) return lo + " .. " + hi;
  return (r.min_exclusive ? "(" : "[") + lo + ", " + hi + (r.max_exclusive ? ")" : "]");
}

Status CheckRanges(const pb::Message& m, const std::string& prefix) {
  const pb::Descriptor* d = m.GetDescriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const FD* f = d->field(i);
    if (f->is_repeated()) continue;
    if (f->cpp_type() == FD::CPPTYPE_MESSAGE) {
      if (Status s = CheckRanges(m.GetReflection()->GetMessage(m, f), prefix + f->name() + ".");
          !s.ok())
        return s;
      continue;
    }
    const std::optional<SettingRange> r = RangeOf(f);
    if (!r) continue;
    const long double v = Value(m, f);
    if (!Within(v, *r))
      return Status::Invalid(prefix + f->name() + " = " + Number(f, v) + " is out of range " +
                             DescribeRange(f, *r));
  }
  return Status::Ok();
}

std::vector<std::string> RangeSchemaProblems(const pb::Descriptor* type,
                                             const std::string& prefix) {
  std::vector<std::string> out;
  for (int i = 0; i < type->field_count(); ++i) {
    const FD* f = type->field(i);
    const std::string name = prefix + f->name();
    if (f->cpp_type() == FD::CPPTYPE_MESSAGE && !f->is_repeated()) {
      for (std::string& p : RangeSchemaProblems(f->message_type(), name + "."))
        out.push_back(std::move(p));
      continue;
    }
    if (f->is_repeated()) continue;
    if (!IsNumber(f)) {
      if (HasRangeOption(f))
        out.push_back(name + ": a range option on a field that is not a number (" + f->type_name() +
                      ")");
      continue;
    }
    const std::optional<SettingRange> r = RangeOf(f);
    if (!r) {
      out.push_back(name + ": a number setting without a range (give it (min) and (max))");
      continue;
    }
    if (!(r->min < r->max)) out.push_back(name + ": an empty range " + DescribeRange(f, *r));
    if (const long double v = DefaultOf(f); !Within(v, *r))
      out.push_back(name + ": its default " + Number(f, v) + " is outside its range " +
                    DescribeRange(f, *r));
  }
  return out;
}

}  // namespace copo::config
