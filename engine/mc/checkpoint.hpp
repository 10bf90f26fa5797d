#pragma once
// Checkpoints of a run (`run --checkpoint-every K`, `run --resume DIR`) and the one binary
// serialization of the run state, shared with the MPI messages (engine/mc/mpi_run.cpp).
//
// DIR/checkpoint.bin, little-endian (engine/util/byte_io.hpp; doubles as their bit patterns):
//   "SVLCHKPT" (8 bytes) | version u32 | payload size u64 | payload | SHA-256 of the payload
//   (64 hex characters)
// payload (version 3): RunIdentity (with the build's sample revision) | config path | samples.csv
// byte count u64 (0: none) | SHA-256 of those samples.csv bytes (string; empty: none) |
//   PipelineState (batches, accumulator, convergence trace, next trace count, stopping
//   schedule).
// Written atomically (write_file_atomic): a reader sees the old or the new checkpoint.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/mc/pipeline.hpp"
#include "engine/util/byte_io.hpp"

namespace servolife {

// 2: RunIdentity::sample_revision; 3: the sketch's per-bin min and max and its zero bin, and
// the SHA-256 of the samples.csv rows the checkpoint covers.
inline constexpr std::uint32_t kCheckpointVersion = 3;

// What defines a run's result: a resumed run must match it exactly. Threads are not part
// of it (they never change a bit).
struct RunIdentity {
  std::string config_sha256;
  std::uint64_t seed = 0;
  std::string plan;
  std::uint64_t requested_samples = 0;
  StoppingRule stopping{};
  std::uint64_t batch_size = 0;
  double horizon = 0.0;
  std::uint64_t exact_storage_cap = 0;
  SketchSettings sketch{};
  double trace_confidence = 0.0;
  double trace_growth = 0.0;
  std::uint32_t sample_revision = 0;  // kSampleRevision (engine/util/version.hpp) of the build
  bool operator==(const RunIdentity&) const = default;
};

// The identity of a run of settings `s` (its config SHA-256 from s.config_sha256, the
// build's sample revision).
RunIdentity run_identity(std::string_view plan, std::uint64_t requested_samples,
                         const RunSettings& s);

// "seed: checkpoint 7, this run 8" for each field that differs (empty: the same run); the
// two sides named `a_name` and `b_name` (an MPI rank's check: "rank 0", "this rank").
std::vector<std::string> identity_differences(const RunIdentity& a, const RunIdentity& b,
                                              std::string_view a_name = "checkpoint",
                                              std::string_view b_name = "this run");
void write_identity(ByteWriter& w, const RunIdentity& id);
RunIdentity read_identity(ByteReader& r);

// What a checkpoint says besides the state.
struct CheckpointHeader {
  RunIdentity identity;
  std::string config;                   // the config path the run reports (summary "config")
  std::uint64_t samples_csv_bytes = 0;  // samples.csv bytes holding the state's rows; 0: none
  std::string samples_csv_sha256;       // of those bytes: the rows are this run's (resume checks)
};

struct Checkpoint {
  CheckpointHeader header;
  PipelineState state;
};

// Serialization of the pieces (exact; read_* throw DecodeError for malformed bytes).
void write_state(ByteWriter& w, const PipelineState& state);
PipelineState read_state(ByteReader& r);
void write_trace_point(ByteWriter& w, const TracePoint& t);
TracePoint read_trace_point(ByteReader& r);

// The deterministic part of a run's result (what every MPI rank receives at the end).
void write_result(ByteWriter& w, const RunResult& result);
RunResult read_result(ByteReader& r);

std::string encode_checkpoint(const CheckpointHeader& header, const PipelineState& state);
// Throws DecodeError naming what is wrong (magic, version, size, checksum, content).
Checkpoint decode_checkpoint(std::string_view bytes);

// DIR/checkpoint.bin.
std::filesystem::path checkpoint_path(const std::filesystem::path& dir);
void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      const PipelineState& state);
// Throws InputError naming the file when it is missing, truncated, corrupt or of another
// version.
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace servolife
