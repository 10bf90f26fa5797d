#pragma once
// Safe output: files are written to a temporary name in the same directory and renamed,
// so a reader never sees a half-written file.
#include <filesystem>
#include <string>
#include <string_view>

namespace servolife {

void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// An output directory (--out) that can be created and written: InputError naming the
// option, the path and the reason otherwise (an existing file there, a parent that is a
// file, no write permission). Creates nothing, so a run refused later leaves no trace; the
// commands call it before their first sample.
void check_output_dir(const std::filesystem::path& dir, std::string_view option = "--out");

// Creates the directory (and its parents); InputError with the reason when it cannot.
void create_output_dir(const std::filesystem::path& dir, std::string_view option = "--out");

// The whole file as bytes; InputError naming the file if it cannot be read.
std::string read_text_file(const std::filesystem::path& path, std::string_view what = "file");

}  // namespace servolife
