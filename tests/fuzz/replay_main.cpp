// The host builds' stand-in for libFuzzer's main: runs a fuzz target once over every
// file of the directories (or files) it is given, in name order, so that the committed
// seed corpus and every crash input found so far replay on each ctest run, under g++
// and, in the host-asan preset, ASan and UBSan. A violated invariant aborts, as it
// does under libFuzzer; a clean pass prints how many inputs ran.
//
//   fuzz_<target> <corpus dir> <regressions dir> [file ...]
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// The regression directories explain themselves in a README.md; it is not an input.
bool is_input(const fs::path& p) {
  return p.filename() != "README.md";
}

std::vector<fs::path> inputs_of(const fs::path& arg) {
  std::vector<fs::path> files;
  std::error_code error;
  if (fs::is_directory(arg, error)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(arg)) {
      if (entry.is_regular_file() && is_input(entry.path())) {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
  } else if (fs::is_regular_file(arg, error)) {
    files.push_back(arg);
  } else {
    (void)std::fprintf(stderr, "replay: %s is neither a file nor a directory\n", arg.c_str());
    std::exit(2);  // a mistyped path must not pass as an empty corpus
  }
  return files;
}

std::vector<std::uint8_t> read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    (void)std::fprintf(stderr, "usage: %s <corpus dir or file>...\n", argv[0]);
    return 2;
  }
  std::size_t ran = 0;
  for (int i = 1; i < argc; ++i) {
    for (const fs::path& file : inputs_of(argv[i])) {
      const std::vector<std::uint8_t> bytes = read_all(file);
      (void)std::printf("replay: %s (%zu bytes)\n", file.c_str(), bytes.size());
      (void)std::fflush(stdout);  // so a crash shows which input it was
      LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      ++ran;
    }
  }
  if (ran == 0) {
    (void)std::fprintf(stderr, "replay: no inputs\n");
    return 1;  // a seed corpus that vanished would otherwise pass silently
  }
  (void)std::printf("replay: %zu inputs, no invariant violated\n", ran);
  return 0;
}
