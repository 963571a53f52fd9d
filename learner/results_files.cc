#include "learner/results_files.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "common/config/trial_file.h"
#include "common/hash.h"

namespace copo::learner {

namespace fs = std::filesystem;

// Column names and values come from IterationMetrics' own definition, so the CSV, the
// JSON lines and the proto cannot drift apart.
std::string CsvRow(const proto::IterationMetrics& m) {
  const auto* d = m.GetDescriptor();
  const auto* r = m.GetReflection();
  std::ostringstream out;
  out.precision(9);
  for (int i = 0; i < d->field_count(); ++i) {
    const auto* f = d->field(i);
    if (i) out << ',';
    switch (f->cpp_type()) {
      case google::protobuf::FieldDescriptor::CPPTYPE_INT64:
        out << r->GetInt64(m, f);
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_INT32:
        out << r->GetInt32(m, f);
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE: {
        const double v = r->GetDouble(m, f);
        if (r->HasField(m, f) && std::isfinite(v)) out << v;  // empty: not measured yet
        break;
      }
      case google::protobuf::FieldDescriptor::CPPTYPE_BOOL:
        out << (r->GetBool(m, f) ? "True" : "False");  // as Tune's (pandas reads them)
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_STRING: {
        const std::string v = r->GetString(m, f);
        if (v.find_first_of(",\"\n") == std::string::npos) {
          out << v;
        } else {
          out << '"';
          for (char c : v) out << (c == '"' ? "\"\"" : std::string(1, c));
          out << '"';
        }
        break;
      }
      default:
        break;
    }
  }
  return out.str();
}

static void AppendJsonString(const std::string& s, std::string* out) {
  *out += '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      *out += '\\';
      *out += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      *out += buf;
    } else {
      *out += static_cast<char>(c);
    }
  }
  *out += '"';
}

template <typename T>
static void AppendNumber(T v, std::string* out) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;  // shortest round trip
  out->append(buf, end);
}

static void AppendJsonValue(const google::protobuf::Message& m,
                            const google::protobuf::FieldDescriptor* f, int index, bool defaults,
                            std::string* out);

// A message as a JSON object, numbers as JSON numbers (MessageToJsonString quotes 64-bit
// integers). Unset fields and non-finite numbers are left out, unless `defaults`: then
// every field is there with the value it acts with (Tune's config holds them all).
void AppendJson(const google::protobuf::Message& m, bool defaults, std::string* out) {
  const auto* d = m.GetDescriptor();
  const auto* r = m.GetReflection();
  *out += '{';
  bool first = true;
  for (int i = 0; i < d->field_count(); ++i) {
    const auto* f = d->field(i);
    using FD = google::protobuf::FieldDescriptor;
    if (f->type() == FD::TYPE_BYTES) continue;  // none in these messages
    std::string value;
    if (f->is_repeated()) {
      if (!defaults && r->FieldSize(m, f) == 0) continue;
      value += '[';
      for (int k = 0; k < r->FieldSize(m, f); ++k) {
        if (k) value += ',';
        AppendJsonValue(m, f, k, defaults, &value);
      }
      value += ']';
    } else {
      if (!r->HasField(m, f) && (!defaults || f->containing_oneof())) continue;
      AppendJsonValue(m, f, -1, defaults, &value);
      if (value.empty()) continue;
    }
    if (!first) *out += ',';
    first = false;
    AppendJsonString(f->name(), out);
    *out += ':';
    *out += value;
  }
  *out += '}';
}

// One value of field f (element `index` when repeated); nothing for a non-finite number.
static void AppendJsonValue(const google::protobuf::Message& m,
                            const google::protobuf::FieldDescriptor* f, int index, bool defaults,
                            std::string* out) {
  using FD = google::protobuf::FieldDescriptor;
  const auto* r = m.GetReflection();
  const bool rep = index >= 0;
  auto finite = [&](double v) {
    if (std::isfinite(v))
      AppendNumber(v, out);
    else if (rep)
      *out += "null";  // keeps the positions of a list
  };
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
      AppendNumber(rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f), out);
      break;
    case FD::CPPTYPE_INT64:
      AppendNumber(rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f), out);
      break;
    case FD::CPPTYPE_UINT32:
      AppendNumber(rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f), out);
      break;
    case FD::CPPTYPE_UINT64:
      AppendNumber(rep ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f), out);
      break;
    case FD::CPPTYPE_DOUBLE:
      finite(rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f));
      break;
    case FD::CPPTYPE_FLOAT: {
      const float v = rep ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f);
      if (std::isfinite(v))
        AppendNumber(v, out);  // as a float: 3e-4, not 0.000300000014
      else
        finite(v);
      break;
    }
    case FD::CPPTYPE_BOOL:
      *out += (rep ? r->GetRepeatedBool(m, f, index) : r->GetBool(m, f)) ? "true" : "false";
      break;
    case FD::CPPTYPE_ENUM:
      AppendJsonString(rep ? r->GetRepeatedEnum(m, f, index)->name() : r->GetEnum(m, f)->name(),
                       out);
      break;
    case FD::CPPTYPE_STRING:
      AppendJsonString(rep ? r->GetRepeatedString(m, f, index) : r->GetString(m, f), out);
      break;
    case FD::CPPTYPE_MESSAGE:
      AppendJson(rep ? r->GetRepeatedMessage(m, f, index) : r->GetMessage(m, f), defaults, out);
      break;
  }
}

// One result.json line: the row and, as Tune's, the trial's config.
std::string JsonRow(const proto::IterationMetrics& row, const std::string& config_json) {
  std::string json;
  AppendJson(row, false, &json);
  json.pop_back();
  if (json.size() > 1) json += ',';
  json += "\"config\":" + config_json + "}";
  return json;
}

// What trial_id hashes: the settings that shape the results, not where or by how many
// processes it runs, nor the budget (a resume may extend it); a field at its stored_default
// hashes as the trials written before it existed.
std::string TrialId(const proto::TrialConfig& trial) {
  proto::TrialConfig t = trial;
  for (const char* name : {"out_dir", "total_env_steps", "workers", "learner_address",
                           "learner_port", "keys_dir", "allow_any_client", "max_message_bytes",
                           "keep_checkpoints", "smoothing_episodes", "worker_silence_limit_s"})
    if (const auto* f = t.GetDescriptor()->FindFieldByName(name))
      t.GetReflection()->ClearField(&t, f);
  config::ClearStoredDefaults(&t);
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream s(&bytes);
    google::protobuf::io::CodedOutputStream c(&s);
    c.SetSerializationDeterministic(true);
    t.SerializeToCodedStream(&c);
  }
  Fnv1a h;
  h.Bytes(bytes.data(), bytes.size());
  char id[17];
  std::snprintf(id, sizeof id, "%08llx", static_cast<unsigned long long>(h.digest() >> 32));
  return id;
}

static std::string JoinCells(const std::vector<std::string>& cells) {
  std::string out;
  for (size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
  return out;
}

// Keeps the header and the rows of iterations <= `iteration` of a progress.csv or
// result.json, so that rows after a checkpoint are written once, by the run that resumes.
// A progress.csv of an older copo, with other columns, is carried over to today's by name
// (a column it lacks left empty), so that the rows the resumed run appends line up.
Status CutRows(const std::string& file, bool csv, int64_t iteration) {
  const fs::path path(file);
  auto damaged = [&](const std::string& what) {
    return Status::Corrupt("cannot resume: " + path.string() + " " + what +
                           "; the checkpoint is at iteration " + std::to_string(iteration) +
                           " (restore the file from a copy: a resume would leave its rows out)");
  };
  std::ifstream in(path);
  if (!in) {
    if (iteration == 0) return Status::Ok();
    return damaged("is missing");
  }
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  in.close();
  std::vector<std::string> kept;
  bool header = csv;
  size_t header_cells = 0;
  const std::vector<std::string>& columns = ProgressColumns();
  std::vector<int> source;  // per column of today's, its index in the file's; empty: same
  int64_t expected = 1;     // the rows up to the checkpoint: 1, 2, ... each once
  for (size_t l = 0; l < lines.size(); ++l) {
    std::string line = lines[l];
    const bool last = l + 1 == lines.size();
    if (header) {
      const std::vector<std::string> old = CsvCells(line);
      header_cells = old.size();
      if (old != columns) {
        for (const std::string& c : columns) {
          const auto at = std::find(old.begin(), old.end(), c);
          source.push_back(at == old.end() ? -1 : static_cast<int>(at - old.begin()));
        }
      }
      kept.push_back(JoinCells(columns));
      header = false;
      continue;
    }
    int64_t it = -1;
    if (csv) {
      const std::vector<std::string> cells = CsvCells(line);
      if (cells.size() != header_cells) {
        // A learner killed while it wrote its last row leaves it cut: that row is after the
        // checkpoint and goes. A cut row anywhere else is damage.
        if (last) break;
        return damaged("has a cut row (line " + std::to_string(l + 1) + ")");
      }
      it = std::strtoll(line.c_str(), nullptr, 10);
      if (!source.empty()) {
        std::vector<std::string> mapped;
        for (int k : source)
          mapped.push_back(k >= 0 && k < static_cast<int>(cells.size()) ? cells[k] : "");
        line = JoinCells(mapped);
      }
    } else {
      proto::IterationMetrics row;
      google::protobuf::util::JsonParseOptions jopt;
      jopt.ignore_unknown_fields = true;
      if (google::protobuf::util::JsonStringToMessage(line, &row, jopt).ok())
        it = row.iteration();
      else if (last)
        break;  // cut by a kill, as above
      else
        return damaged("has a line that is not a row (line " + std::to_string(l + 1) + ")");
    }
    if (it < 1 || it > iteration) continue;
    if (it != expected)
      return damaged("has iteration " + std::to_string(it) + " where " + std::to_string(expected) +
                     " belongs");
    ++expected;
    kept.push_back(line);
  }
  if (expected != iteration + 1)
    return damaged(expected == 1 ? "holds no rows"
                                 : "ends at iteration " + std::to_string(expected - 1));
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const auto& l : kept) out << l << '\n';
    if (!out) return Status::IoError("cannot rewrite " + path.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Status::IoError("cannot rewrite " + path.string() + ": " + ec.message());
  return Status::Ok();
}

std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      cells.emplace_back();
      continue;
    }
    cells.back() += c;
  }
  return cells;
}

const std::vector<std::string>& ProgressColumns() {
  static const auto* columns = [] {
    auto* v = new std::vector<std::string>;
    const auto* d = proto::IterationMetrics::descriptor();
    for (int i = 0; i < d->field_count(); ++i) v->push_back(d->field(i)->name());
    return v;
  }();
  return *columns;
}

}  // namespace copo::learner
