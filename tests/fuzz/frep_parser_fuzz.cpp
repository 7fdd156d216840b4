// SPDX-License-Identifier: MIT
// libFuzzer target of the .frep reader and writer: any input either parses or throws
// frep::Error, never crashes; and whatever parses prints to text that parses again and prints
// the same (the writer's output is a fixed point of print(parse(.))).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "frep/error.hpp"
#include "frep/exchange/frep_reader.hpp"
#include "frep/exchange/frep_writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace frep::exchange;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ReadOptions options;
  options.allow_files = false;  // no `use`, no library part files: the input is all there is
  std::string printed;
  try {
    printed = print_frep(parse_frep(text, "fuzz.frep", options));
  } catch (const frep::Error&) {
    return 0;  // rejected with a message: the expected outcome for most inputs
  }
  try {
    const std::string again = print_frep(parse_frep(printed, "printed.frep", options));
    if (again != printed) {
      std::fprintf(stderr, "print(parse(print(m))) differs from print(m):\n%s\n----\n%s\n",
                   printed.c_str(), again.c_str());
      std::abort();
    }
  } catch (const frep::Error& e) {
    std::fprintf(stderr, "printed text does not read back: %s\n----\n%s\n", e.what(),
                 printed.c_str());
    std::abort();
  }
  return 0;
}
