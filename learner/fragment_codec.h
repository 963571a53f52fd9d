// TrainBatch <-> FragmentBatch: the same fields in memory and on the wire.
#pragma once

#include "learner/batch.h"
#include "proto/messages.pb.h"

namespace copo::learner {

void BatchToProto(const TrainBatch& batch, proto::FragmentBatch* out);
// Appends the fragments of `in` to *batch (whose dims must match; see Validate).
void AppendProto(const proto::FragmentBatch& in, TrainBatch* batch);

}  // namespace copo::learner
