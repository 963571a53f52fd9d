// The success rates the CoPO authors published (the paper's Table 1 and their repository's
// MetaDrive 0.2.5 benchmark, both its rounds), which copo's results are compared with. They live in
// one file, data/published_success.csv (its header says where each figure comes from), which the
// build embeds here and plot/copo_plot.py reads: no figure is written anywhere else.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"

namespace copo::evaluation {

// One row of data/published_success.csv. The figures are the text as published ("82.90"),
// empty where the source gives none.
struct PublishedSuccess {
  std::string algorithm;  // copo's name: ipo, mfpo, cl, copo
  std::string variant;    // mfpo's critic in the benchmark (mean_field, concat); else empty
  std::string scenario;
  std::string paper_mean, paper_std;          // the paper's Table 1
  std::string benchmark_mean, benchmark_std;  // the repository's MetaDrive 0.2.5 benchmark
  // The same benchmark's first round (July 2022, a MetaDrive with the tag's rules).
  std::string benchmark_2022_07_mean, benchmark_2022_07_std;
  std::string npz;                 // the authors' population file of the row, if any
  std::string authors_checkpoint;  // the authors' own figure for that file, if any
  std::string source;              // which sources gave the figures: "paper+benchmark", ...
};

// The rows of a published-success CSV text; an error naming the line of a malformed one
// (a missing column, a figure that is not a number, an unknown scenario).
StatusOr<std::vector<PublishedSuccess>> ParsePublishedSuccess(const std::string& csv);
// The rows of data/published_success.csv as the build embedded it.
const StatusOr<std::vector<PublishedSuccess>>& PublishedSuccessRows();
// The embedded file's text.
const char* PublishedSuccessCsv();

}  // namespace copo::evaluation
