#pragma once
// run_samples over MPI ranks: the distributed counterpart of run_samples with the same
// signature and the same result, bit for bit, for any number of ranks and threads.
//
// Under `mpirun -np K` (a build with -DSERVOLIFE_MPI=ON) every rank runs the same command
// up to this call. Rank 0 hands out batch indices dynamically (a few batches in flight per
// rank), every rank evaluates its batches in its own oneTBB pipeline (rank 0 too), the other
// ranks send each batch's BatchSummary (and its per-sample results when rank 0 has an
// on_sample callback) to rank 0, which accumulates them in batch order through the same
// RunSink as run_samples: stopping rules decide from the in-order prefix, checkpoints and
// progress happen on rank 0. At the end rank 0 broadcasts the result, so every rank returns
// the same RunResult and a command can go on in lockstep (only rank 0 writes: see
// is_output_rank()). Callbacks (on_sample, on_checkpoint) and `progress` are used on rank 0
// only; stop_flag is read on rank 0.
//
// Any command distributes its runs by calling run_samples_distributed instead of
// run_samples. Without MPI (or with one rank) it is run_samples.
#include "engine/mc/pipeline.hpp"
#include "engine/util/mpi_rank.hpp"

namespace servolife {

#if SERVOLIFE_MPI
RunResult run_samples_distributed(const RunSettings& settings, const BatchEvaluator& evaluator,
                                  const SamplingPlan& plan, ProgressSink* progress = nullptr);
#else
inline RunResult run_samples_distributed(const RunSettings& settings,
                                         const BatchEvaluator& evaluator, const SamplingPlan& plan,
                                         ProgressSink* progress = nullptr) {
  return run_samples(settings, evaluator, plan, progress);
}
#endif

}  // namespace servolife
