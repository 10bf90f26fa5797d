#pragma once
// Whole-number command-line values (--samples, --seed, --threads, --sample), parsed by
// servolife rather than by CLI11's conversion so that a bad value (0, -5, 1e30, "ten", an
// overflow) is an InputError that names the option, the text given and what is allowed.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace servolife {

inline constexpr std::uint64_t kMaxSamplesOption = 1'000'000'000'000ULL;  // --samples
inline constexpr std::uint64_t kMaxThreadsOption = 1024;                  // --threads

// `text` as a whole number in [lo, hi]: decimal digits, or scientific notation whose value is
// exactly a whole number ("1e6"). Throws InputError "OPTION TEXT ...; allowed: ALLOWED".
std::uint64_t parse_whole_option(std::string_view option, const std::string& text, std::uint64_t lo,
                                 std::uint64_t hi, std::string_view allowed);

// The run options every sampling command shares, through parse_whole_option: --samples (1 to
// 1e12), --seed (0 to 2^64 - 1), --threads (0 = all cores, to 1024). The targets must outlive
// the parse (members of the command's option struct).
void add_samples_option(CLI::App* cmd, std::optional<std::uint64_t>& samples,
                        const std::string& help);
void add_seed_option(CLI::App* cmd, std::optional<std::uint64_t>& seed, const std::string& help);
void add_threads_option(CLI::App* cmd, std::optional<int>& threads);

}  // namespace servolife
