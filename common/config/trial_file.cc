#include "common/config/trial_file.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/transport/keys.h"
#include "proto/options.pb.h"

namespace copo::config {
namespace {

// Collects the parser's first complaint as "file:line:col: message".
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  explicit FirstError(std::string file) : file_(std::move(file)) {}
  void AddError(int line, int column, const std::string& message) override {
    if (error_.empty())
      error_ = file_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
               message;
  }
  const std::string& error() const { return error_; }

 private:
  std::string file_, error_;
};

}  // namespace

StatusOr<proto::TrialConfig> ReadTrialFile(const std::string& given) {
  // A results folder stands for its trial.
  std::string path = given;
  std::error_code ec;
  if (std::filesystem::is_directory(given, ec)) {
    path = (std::filesystem::path(given) / "params.txtpb").string();
    if (!std::filesystem::exists(path, ec))
      return Status::NotFound(given + " is a folder with no params.txtpb; give a trial file");
  }
  std::ifstream f(path);
  if (!f) return Status::NotFound("cannot read trial file " + path);
  std::stringstream text;
  text << f.rdbuf();
  proto::TrialConfig trial;
  google::protobuf::TextFormat::Parser parser;
  FirstError errors(path);
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text.str(), &trial))
    return Status::Invalid(errors.error().empty() ? "cannot parse " + path : errors.error());
  return trial;
}

namespace {

void FillStoredDefaults(google::protobuf::Message* m, const std::string& prefix,
                        std::vector<std::string>* filled) {
  namespace pb = google::protobuf;
  const pb::Descriptor* d = m->GetDescriptor();
  const pb::Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    const std::string path = prefix + f->name();
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (r->HasField(*m, f)) FillStoredDefaults(r->MutableMessage(m, f), path + ".", filled);
      continue;
    }
    if (r->HasField(*m, f) || !f->options().HasExtension(proto::stored_default)) continue;
    const std::string& value = f->options().GetExtension(proto::stored_default);
    if (!pb::TextFormat::ParseFieldValueFromString(value, f, m))
      continue;  // a schema error: proto/options_test checks every stored_default parses
    filled->push_back(path);
  }
}

}  // namespace

void ClearStoredDefaults(google::protobuf::Message* m) {
  namespace pb = google::protobuf;
  const pb::Descriptor* d = m->GetDescriptor();
  const pb::Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->is_repeated() || !r->HasField(*m, f)) continue;
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      ClearStoredDefaults(r->MutableMessage(m, f));
      continue;
    }
    if (!f->options().HasExtension(proto::stored_default)) continue;
    std::unique_ptr<pb::Message> stored(m->New());
    if (!pb::TextFormat::ParseFieldValueFromString(f->options().GetExtension(proto::stored_default),
                                                   f, stored.get()))
      continue;
    std::string now, then;
    pb::TextFormat::PrintFieldValueToString(*m, f, -1, &now);
    pb::TextFormat::PrintFieldValueToString(*stored, f, -1, &then);
    if (now == then) r->ClearField(m, f);
  }
}

std::vector<std::string> FillStoredDefaults(google::protobuf::Message* m) {
  std::vector<std::string> filled;
  FillStoredDefaults(m, "", &filled);
  return filled;
}

StatusOr<proto::TrialConfig> ReadStoredTrial(const std::string& path) {
  auto trial = ReadTrialFile(path);
  if (trial.ok()) FillStoredDefaults(&trial.value());
  return trial;
}

Status WriteTrialFile(const std::string& path, const proto::TrialConfig& trial) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(trial, &text);
  std::ofstream f(path, std::ios::trunc);
  f << text;
  if (!f) return Status::IoError("cannot write " + path);
  return Status::Ok();
}

StatusOr<transport::Security> ServerSecurity(const std::string& keys_dir) {
  auto pair = transport::LoadKeyPair(keys_dir, "learner");
  if (!pair.ok()) return pair.status();
  auto clients = transport::LoadAuthorisedKeys(keys_dir);
  if (!clients.ok()) return clients.status();
  transport::Security s;
  s.curve = true;
  s.public_key = pair->first;
  s.secret_key = pair->second;
  s.authorised_clients = clients.value();
  return s;
}

StatusOr<transport::Security> ClientSecurity(const std::string& keys_dir,
                                             const std::string& client) {
  auto pair = transport::LoadKeyPair(keys_dir, client);
  if (!pair.ok()) return pair.status();
  auto server = transport::LoadPublicKey(keys_dir + "/learner.pub");
  if (!server.ok()) return server.status();
  transport::Security s;
  s.curve = true;
  s.public_key = pair->first;
  s.secret_key = pair->second;
  s.server_public_key = server.value();
  return s;
}

}  // namespace copo::config
