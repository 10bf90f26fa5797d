#pragma once
// DIR/samples.csv of `servolife run --samples-csv`: one row per accumulated sample, in index
// order, streamed to DIR/samples.csv.tmp (created exclusively, never through a symbolic link)
// and renamed on commit(). Its SHA-256 is kept as it is written, so a checkpoint records the
// checksum of the rows it covers without reading them again. A resumed run reopens the rows a
// checkpoint covers (checked against that checksum, the file cut to the checkpoint's byte
// count) and appends.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/run/run_setup.hpp"
#include "engine/util/output.hpp"
#include "engine/util/sha256.hpp"

namespace servolife {

class SamplesCsv {
 public:
  // A new file with its header.
  SamplesCsv(const std::filesystem::path& path, const PreparedRun& run);
  // Continue DIR/samples.csv.tmp (a run that died) or DIR/samples.csv (an interrupted run)
  // after its first `bytes` bytes: InputError if neither holds that many bytes, or if their
  // SHA-256 is not `sha256` (the rows of another run). Changes nothing until reopen().
  SamplesCsv(const std::filesystem::path& path, const PreparedRun& run, std::uint64_t bytes,
             const std::string& sha256);
  // The resumed file as samples.csv.tmp, cut to the checkpoint's bytes, ready to append.
  void reopen();
  ~SamplesCsv();
  SamplesCsv(const SamplesCsv&) = delete;
  SamplesCsv& operator=(const SamplesCsv&) = delete;

  void add(std::uint64_t index, const SampleResult& r);
  // Write out; the byte count of the rows so far (for a checkpoint).
  std::uint64_t flush();
  std::string sha256() const { return hash_.hex(); }  // of the rows so far (after flush())
  void commit();                                      // close and rename to the final name

 private:
  void write_out();

  std::filesystem::path path_, tmp_;
  bool from_final_ = false;  // resumed from samples.csv (not yet renamed back to .tmp)
  FileDescriptor fd_;
  bool fresh_ = false;  // a new file (removed if never committed)
  std::string buffer_;  // rows not yet written
  Sha256 hash_;         // of every byte written to the file
  std::uint64_t bytes_ = 0;
  const PreparedRun& run_;
  PlanCursor cursor_;  // holds the plan's current LHS block: no recomputation per row
  std::vector<double> u_;
};

}  // namespace servolife
