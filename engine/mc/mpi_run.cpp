#include "engine/mc/mpi_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "engine/mc/batch_pipeline.hpp"
#include "engine/mc/checkpoint.hpp"
#include "engine/mc/run_sink.hpp"
#include "engine/mc/sample_error.hpp"
#include "engine/util/byte_io.hpp"
#include "engine/util/mpi_session.hpp"

namespace servolife {

namespace {

// Messages (MPI_BYTE payloads, engine/util/byte_io.hpp encoding):
//   root -> worker  kTagWork   batch index u64
//   root -> worker  kTagEnd    halt u8 (1: the run stopped, skip what is queued)
//   worker -> root  kTagResult batch index u64 | BatchSummary | [results]
//   worker -> root  kTagDone   (empty) the worker's pipeline has ended
// Messages between two ranks arrive in the order sent (MPI's non-overtaking rule).
enum Tag : int { kTagWork = 11, kTagEnd = 12, kTagResult = 13, kTagDone = 14 };
constexpr auto kPollInterval = std::chrono::microseconds(200);
constexpr double kDrainTimeout_s = 60.0;  // after a stop, for the ranks' last batches

std::uint64_t batch_count(const RunSettings& s) {
  return (s.stopping.samples + s.batch_size - 1) / s.batch_size;
}

BatchJob job_of(const RunSettings& s, std::uint64_t index) {
  const std::uint64_t first = index * s.batch_size;
  const auto count =
      static_cast<std::size_t>(std::min<std::uint64_t>(s.batch_size, s.stopping.samples - first));
  return {index, first, count};
}

void send_bytes(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

std::string receive_probed(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

std::optional<MPI_Status> probe(int source) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  return status;
}

// An error on any rank ends the job: the other ranks would wait for it forever.
[[noreturn]] void abort_on(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const SampleError& e) {
    mpi_abort(sample_failure_message(e, "CONFIG").c_str(), 2);
  } catch (const std::exception& e) {
    mpi_abort(e.what(), 1);
  }
  mpi_abort("unknown error", 1);
}

// The local oneTBB pipeline on a thread of its own: the main thread stays free for MPI.
class PipelineThread {
 public:
  template <class Body>
  explicit PipelineThread(Body body)
      : thread_([this, body] {
          try {
            body();
          } catch (...) {
            error_ = std::current_exception();
          }
          done_.store(true, std::memory_order_release);
        }) {}
  ~PipelineThread() {
    if (thread_.joinable()) thread_.join();
  }
  bool done() const { return done_.load(std::memory_order_acquire); }
  void join() {
    thread_.join();
    if (error_) abort_on(error_);
  }

 private:
  std::exception_ptr error_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

void write_results(ByteWriter& w, std::span<const SampleResult> results) {
  w.put<std::uint64_t>(results.size());
  for (const SampleResult& r : results) {
    w.put(r.life);
    w.put(static_cast<std::uint8_t>(r.mode));
    w.put_bool(r.censored);
    w.put(r.failure_class);
  }
}

void read_results(ByteReader& r, std::vector<SampleResult>& out) {
  out.resize(r.get_size(sizeof(double) + 2 + sizeof(std::int32_t)));
  for (SampleResult& x : out) {
    x.life = r.get<double>();
    const auto mode = r.get<std::uint8_t>();
    if (mode > 2) throw DecodeError("failure mode out of range");
    x.mode = static_cast<FailureMode>(mode);
    x.censored = r.get_bool();
    x.failure_class = r.get<std::int32_t>();
  }
}

// A batch evaluated on some rank, waiting for its turn in batch order.
struct PendingBatch {
  std::uint64_t first = 0;
  std::vector<SampleResult> results;  // empty unless rank 0 has an on_sample callback
  BatchSummary summary;
};

// Rank 0's bytes to every rank: `bytes` is rank 0's on entry there, the same on exit elsewhere.
void broadcast_from_root(std::string& bytes) {
  std::uint64_t size = bytes.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  bytes.resize(size);
  MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
}

// What every rank must agree on before sampling, checked on the workers: the run's identity
// as a checkpoint records it (engine/mc/checkpoint.hpp: config SHA-256, the build's sample
// revision, seed, plan, samples, stopping rule, batch size, accumulator settings), so that a
// rank that read another copy of the config, runs another build or got other options is
// refused by name, and the resume point. `send_results` is rank 0's word to the workers.
struct StartInfo {
  RunIdentity identity;
  std::uint64_t first_batch = 0;
  bool send_results = false;
};

StartInfo start_info(const RunSettings& s, const SamplingPlan& plan, std::uint64_t first_batch) {
  return {run_identity(to_string(plan.kind()), s.stopping.samples, s), first_batch,
          static_cast<bool>(s.on_sample)};
}

// Rank 0's StartInfo on every rank.
StartInfo broadcast_start(const StartInfo& mine) {
  ByteWriter w;
  write_identity(w, mine.identity);
  w.put(mine.first_batch);
  w.put_bool(mine.send_results);
  std::string bytes = w.take();
  broadcast_from_root(bytes);
  ByteReader r(bytes);
  StartInfo root;
  root.identity = read_identity(r);
  root.first_batch = r.get<std::uint64_t>();
  root.send_results = r.get_bool();
  return root;
}

// "seed: rank 0 7, this rank 8; ..." for each field on which this rank differs from rank 0.
std::string start_differences(const StartInfo& root, const StartInfo& mine) {
  std::vector<std::string> diffs =
      identity_differences(root.identity, mine.identity, "rank 0", "this rank");
  if (root.first_batch != mine.first_batch) {
    diffs.push_back(fmt::format("resume point (batches): rank 0 {}, this rank {}", root.first_batch,
                                mine.first_batch));
  }
  std::string text;
  for (const std::string& d : diffs) text += (text.empty() ? "" : "; ") + d;
  return text;
}

// ---- worker ranks ----------------------------------------------------------------------

class WorkerQueue final : public BatchFeed {
 public:
  explicit WorkerQueue(const RunSettings& s) : s_(s) {}
  void push(std::uint64_t index) {
    {
      std::lock_guard lock(m_);
      jobs_.push_back(index);
    }
    cv_.notify_one();
  }
  void close(bool halt) {
    {
      std::lock_guard lock(m_);
      closed_ = true;
      if (halt) halt_.store(true, std::memory_order_release);
    }
    cv_.notify_all();
  }
  const std::atomic<bool>& halt() const { return halt_; }
  std::optional<BatchJob> next() override {
    std::unique_lock lock(m_);
    cv_.wait(lock, [this] { return !jobs_.empty() || closed_; });
    if (jobs_.empty() || halt_.load(std::memory_order_acquire)) return std::nullopt;
    const std::uint64_t index = jobs_.front();
    jobs_.pop_front();
    return job_of(s_, index);
  }

 private:
  const RunSettings& s_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::uint64_t> jobs_;
  bool closed_ = false;
  std::atomic<bool> halt_{false};
};

class Outbox {
 public:
  void push(std::string message) {
    std::lock_guard lock(m_);
    messages_.push_back(std::move(message));
  }
  std::optional<std::string> pop() {
    std::lock_guard lock(m_);
    if (messages_.empty()) return std::nullopt;
    std::string m = std::move(messages_.front());
    messages_.pop_front();
    return m;
  }

 private:
  std::mutex m_;
  std::deque<std::string> messages_;
};

void run_worker(const RunSettings& s, const BatchEvaluator& evaluator, const SamplingPlan& plan,
                int threads, bool send_results) {
  WorkerQueue queue(s);
  Outbox outbox;
  const AccumulatorSettings acc = accumulator_settings(s);
  PipelineThread pipeline([&] {
    evaluate_batches(s.seed, threads, evaluator, plan, acc, queue, queue.halt(), [&](Slot& slot) {
      if (slot.skipped) return;
      ByteWriter w;
      w.put(slot.job.index);
      slot.summary.serialize(w);
      if (send_results) write_results(w, slot.results);
      outbox.push(w.take());
    });
  });
  for (;;) {
    bool idle = true;
    while (const auto status = probe(0)) {
      idle = false;
      const std::string bytes = receive_probed(*status);
      ByteReader r(bytes);
      if (status->MPI_TAG == kTagWork) {
        queue.push(r.get<std::uint64_t>());
      } else if (status->MPI_TAG == kTagEnd) {
        queue.close(r.get<std::uint8_t>() != 0);
      }
    }
    const bool finished = pipeline.done();
    while (auto message = outbox.pop()) {
      idle = false;
      send_bytes(*message, 0, kTagResult);
    }
    if (finished) break;
    if (idle) std::this_thread::sleep_for(kPollInterval);
  }
  pipeline.join();
  send_bytes({}, 0, kTagDone);
}

// ---- rank 0 ----------------------------------------------------------------------------

class Coordinator {
 public:
  Coordinator(const RunSettings& s, ProgressSink* progress, const std::vector<int>& windows)
      : s_(s),
        sink_(s, progress, RunSink::Clock::now()),
        windows_(windows),
        next_(sink_.batches()),
        total_(batch_count(s)),
        ended_(windows.size(), false),
        done_(windows.size(), false) {
    ended_[0] = done_[0] = true;  // rank 0 itself: the local pipeline
  }

  // Batch indices for the local pipeline, taken from the same counter as the workers'.
  class LocalFeed final : public BatchFeed {
   public:
    explicit LocalFeed(Coordinator& c) : c_(c) {}
    std::optional<BatchJob> next() override {
      const auto index = c_.take();
      if (!index) return std::nullopt;
      return job_of(c_.s_, *index);
    }

   private:
    Coordinator& c_;
  };

  void add_local(const Slot& slot) {
    if (slot.skipped) {
      ++local_discarded_;
      return;
    }
    PendingBatch b;
    b.first = slot.job.first;
    if (s_.on_sample) b.results.assign(slot.results.begin(), slot.results.end());
    b.summary = slot.summary;
    std::lock_guard lock(m_);
    ready_.emplace(slot.job.index, std::move(b));
  }

  const std::atomic<bool>& halt() const { return halted_; }

  RunResult run(PipelineThread& local) {
    for (int w = 1; w < static_cast<int>(windows_.size()); ++w) {
      for (int k = 0; k < windows_[w] && !ended_[w]; ++k) assign(w);
    }
    std::optional<RunSink::Clock::time_point> halted_at;
    for (;;) {
      bool idle = !receive_all();
      idle = !merge_ready() && idle;
      sink_.check_stop_flag();
      if (sink_.halt().load() && !halted_.load()) halt_everyone();
      if (halted_.load() && !halted_at) halted_at = RunSink::Clock::now();
      if (local.done() && std::all_of(done_.begin(), done_.end(), [](bool d) { return d; })) {
        break;
      }
      if (halted_at && seconds_since(*halted_at) > kDrainTimeout_s) report_stuck_ranks();
      if (idle) std::this_thread::sleep_for(kPollInterval);
    }
    local.join();
    merge_ready();
    if (!sink_.stopped() && sink_.batches() != total_) {
      mpi_abort("internal error: batches missing after every rank ended", 1);
    }
    sink_.finish();
    RunResult r = sink_.take_result();
    r.discarded_batches += local_discarded_ + remote_discarded_;
    return r;
  }

 private:
  static double seconds_since(RunSink::Clock::time_point t) {
    return std::chrono::duration<double>(RunSink::Clock::now() - t).count();
  }

  std::optional<std::uint64_t> take() {
    std::lock_guard lock(m_);
    if (halted_.load() || next_ >= total_) return std::nullopt;
    if (s_.stop_flag && s_.stop_flag->load(std::memory_order_relaxed)) return std::nullopt;
    return next_++;
  }

  // One more batch for worker w, or the end of its work.
  void assign(int w) {
    if (const auto index = take()) {
      ByteWriter m;
      m.put(*index);
      send_bytes(m.bytes(), w, kTagWork);
      return;
    }
    ByteWriter m;
    m.put<std::uint8_t>(halted_.load() ? 1 : 0);
    send_bytes(m.bytes(), w, kTagEnd);
    ended_[w] = true;
  }

  void halt_everyone() {
    halted_.store(true);
    for (int w = 1; w < static_cast<int>(windows_.size()); ++w) {
      if (!ended_[w]) assign(w);  // take() refuses now: the end, with halt
    }
  }

  // Handle every message that has arrived; whether there was any.
  bool receive_all() {
    bool any = false;
    while (const auto status = probe(MPI_ANY_SOURCE)) {
      any = true;
      const int w = status->MPI_SOURCE;
      const std::string bytes = receive_probed(*status);
      if (status->MPI_TAG == kTagDone) {
        done_[w] = true;
        continue;
      }
      if (halted_.load()) {
        ++remote_discarded_;
      } else {
        ByteReader r(bytes);
        const auto index = r.get<std::uint64_t>();
        PendingBatch b;
        b.first = index * s_.batch_size;
        BatchSummary::deserialize_into(r, b.summary);
        if (s_.on_sample) read_results(r, b.results);
        std::lock_guard lock(m_);
        ready_.emplace(index, std::move(b));
      }
      if (!ended_[w]) assign(w);
    }
    return any;
  }

  // Accumulate the batches that are next in order; whether any was.
  bool merge_ready() {
    bool any = false;
    for (;;) {
      PendingBatch b;
      {
        std::lock_guard lock(m_);
        const auto it = ready_.find(sink_.batches());
        if (it == ready_.end()) break;
        b = std::move(it->second);
        ready_.erase(it);
      }
      any = true;
      sink_.consume(b.first, b.results, b.summary);
      if (sink_.halt().load()) {
        std::lock_guard lock(m_);
        for (std::size_t k = 0; k < ready_.size(); ++k) sink_.discard();
        ready_.clear();
        break;
      }
    }
    return any;
  }

  [[noreturn]] void report_stuck_ranks() {
    std::string ranks;
    for (std::size_t w = 1; w < done_.size(); ++w) {
      if (!done_[w]) ranks += fmt::format(" {}", w);
    }
    mpi_abort(fmt::format("the run stopped but rank(s){} did not finish within {} s; aborting "
                          "the job (resume from the last checkpoint with --resume)",
                          ranks, kDrainTimeout_s)
                  .c_str(),
              1);
  }

  const RunSettings& s_;
  RunSink sink_;
  std::vector<int> windows_;
  std::mutex m_;  // next_, ready_ (shared with the local pipeline's thread)
  std::uint64_t next_;
  const std::uint64_t total_;
  std::map<std::uint64_t, PendingBatch> ready_;
  std::atomic<bool> halted_{false};
  std::vector<bool> ended_, done_;
  std::atomic<std::uint64_t> local_discarded_{0};
  std::uint64_t remote_discarded_ = 0;
};

RunResult run_root(const RunSettings& s, const BatchEvaluator& evaluator, const SamplingPlan& plan,
                   ProgressSink* progress, int threads, const std::vector<int>& windows) {
  Coordinator coordinator(s, progress, windows);
  Coordinator::LocalFeed feed(coordinator);
  const AccumulatorSettings acc = accumulator_settings(s);
  PipelineThread local([&] {
    evaluate_batches(s.seed, threads, evaluator, plan, acc, feed, coordinator.halt(),
                     [&](Slot& slot) { coordinator.add_local(slot); });
  });
  return coordinator.run(local);
}

// Rank 0's result to every rank (so that a command goes on in lockstep).
RunResult broadcast_result(const RunResult* root_result) {
  std::string bytes;
  if (root_result) {
    ByteWriter w;
    write_result(w, *root_result);
    bytes = w.take();
  }
  broadcast_from_root(bytes);
  if (root_result) return *root_result;
  ByteReader r(bytes);
  return read_result(r);
}

}  // namespace

RunResult run_samples_distributed(const RunSettings& settings, const BatchEvaluator& evaluator,
                                  const SamplingPlan& plan, ProgressSink* progress) {
  if (mpi_ranks() <= 1) return run_samples(settings, evaluator, plan, progress);
  check_run_settings(settings, evaluator, plan);
  const auto t0 = RunSink::Clock::now();
  const int rank = mpi_rank();
  const ThreadLimit limit(settings.threads);

  // Every rank: the same run? And how many batches each worker keeps in flight.
  const std::uint64_t first_batch = settings.resume ? settings.resume->batches : 0;
  const StartInfo mine = start_info(settings, plan, first_batch);
  const StartInfo root = broadcast_start(mine);
  if (rank != 0) {
    const std::string differences = start_differences(root, mine);
    if (!differences.empty()) {
      mpi_abort(("the ranks disagree on the run (every rank must run the same build on the same "
                 "config and options): " +
                 differences)
                    .c_str(),
                2);
    }
  }
  const int window = 4 * limit.threads() + limit.threads();  // tokens + one batch a thread
  std::vector<int> windows(static_cast<std::size_t>(mpi_ranks()));
  MPI_Gather(&window, 1, MPI_INT, windows.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total_threads = 0;
  const int my_threads = limit.threads();
  MPI_Reduce(&my_threads, &total_threads, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);

  if (rank != 0) {
    run_worker(settings, evaluator, plan, limit.threads(), root.send_results);
    return broadcast_result(nullptr);
  }
  RunResult result = run_root(settings, evaluator, plan, progress, limit.threads(), windows);
  result.threads = total_threads;
  result.tokens = static_cast<std::size_t>(std::accumulate(windows.begin(), windows.end(), 0));
  result.elapsed_s = std::chrono::duration<double>(RunSink::Clock::now() - t0).count();
  return broadcast_result(&result);
}

}  // namespace servolife
