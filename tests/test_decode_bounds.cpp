// Decoding a checkpoint or MPI message allocates only what the bytes justify: a quantile
// sketch whose settings need more than 1e6 bins (the constructor allows up to 1e8, 1.6 GB)
// is refused before the bins are allocated (seen while writing the checkpoint fuzz target).
#include <catch2/catch.hpp>

#include "engine/stats/quantile_sketch.hpp"
#include "engine/util/byte_io.hpp"

using namespace servolife;

namespace {

std::string sketch_bytes(double lower, double upper, double width) {
  ByteWriter w;
  w.put(lower);
  w.put(upper);
  w.put(width);
  w.put<std::uint64_t>(0);  // no non-empty bins
  w.put<std::uint64_t>(0);  // total
  w.put(1.0);               // min
  w.put(0.0);               // max
  return w.bytes();
}

}  // namespace

TEST_CASE("a sketch needing more than 1e6 bins is not decoded", "[checkpoint]") {
  // ln(1e9) / ln(1 + 1e-5) = 2.07e6 bins.
  const std::string big = sketch_bytes(1.0, 1e9, 1e-5);
  ByteReader r(big);
  CHECK_THROWS_AS(QuantileSketch::deserialize(r), DecodeError);
  ByteReader again(big);
  CHECK_THROWS_WITH(QuantileSketch::deserialize(again), Catch::Contains("at most 1000000"));
  // The default settings (2.07e4 bins) decode.
  const SketchSettings d;
  const std::string ok = sketch_bytes(d.lower, d.upper, d.relative_width);
  ByteReader fine(ok);
  CHECK(QuantileSketch::deserialize(fine).count() == 0);
}
