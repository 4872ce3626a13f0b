// libFuzzer target: the VDB loader from memory, loading the first float grid. OpenVDB's own parse
// runs in a child process (its crashes, hangs and memory blow-ups must come back as errors), so the
// fuzzer's coverage is of what the engine does with the reader's result; every input forks.
#include <cstddef>
#include <cstdint>

#include "assets/vdb_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hybrid::readVdbFromMemory(data, size, "fuzz.vdb", "", /*seconds=*/1);  // a hang costs 1 s, not 10
  return 0;
}
