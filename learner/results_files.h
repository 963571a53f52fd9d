// The results files the learner writes into a trial's folder: progress.csv and result.json,
// one row per iteration (copo's columns and Ray Tune's names for them), and the trial's id.
// Columns and values come from IterationMetrics' own definition (proto/messages.proto), so
// the CSV, the JSON lines and the proto cannot drift apart.
#pragma once

#include <google/protobuf/message.h>

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::learner {

// progress.csv columns, in order (stable names).
const std::vector<std::string>& ProgressColumns();
// The cells of one progress.csv line as written, quotes kept: commas inside quotes do not
// split.
std::vector<std::string> CsvCells(const std::string& line);
// One progress.csv line (no newline).
std::string CsvRow(const proto::IterationMetrics& row);

// A message as a JSON object appended to *out, numbers as JSON numbers (MessageToJsonString
// quotes 64-bit integers). Unset fields and non-finite numbers are left out, unless
// `defaults`: then every field is there with the value it acts with.
void AppendJson(const google::protobuf::Message& m, bool defaults, std::string* out);
// One result.json line: the row and, as Tune's, the trial's config (AppendJson of it).
std::string JsonRow(const proto::IterationMetrics& row, const std::string& config_json);

// What trial_id hashes: the settings that shape the results, not where or by how many
// processes it runs, nor the budget; a field at its stored_default hashes as the trials
// written before it existed.
std::string TrialId(const proto::TrialConfig& trial);

// Keeps the header and the rows of iterations <= `iteration` of a progress.csv (csv) or
// result.json, so that rows after a checkpoint are written once, by the run that resumes;
// damage (a missing file, a cut or missing row before the checkpoint) is Corrupt.
Status CutRows(const std::string& path, bool csv, int64_t iteration);

}  // namespace copo::learner
