#include "common/config/trial_file.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/transport/keys.h"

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
