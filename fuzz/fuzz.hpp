#pragma once
// What the fuzz targets share. Each target is a libFuzzer entry point (LLVMFuzzerTestOneInput); built
// with clang and FORMSIM_FUZZ it is a fuzzer, otherwise replay_main.cpp turns it into a program that
// runs every file it is given once (the seed corpus and every input that once failed, in ctest).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

// The entry point every target defines (libFuzzer's interface).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace formsim::fuzz {

// A rejection must be one line a person can read: no line end, at most `max_bytes`.
inline void require_one_line(std::string_view what, std::size_t max_bytes) {
  if (what.find('\n') != std::string_view::npos || what.size() > max_bytes || what.empty()) {
    std::fprintf(stderr, "fuzz: the error is not one readable line (%zu bytes): %.300s\n", what.size(),
                 std::string(what).c_str());
    std::abort();
  }
}

[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "fuzz: %s\n", what);
  std::abort();
}

}  // namespace formsim::fuzz
